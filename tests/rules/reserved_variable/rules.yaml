version: 1
predicates:
  p: [symbol]
rules:
  r:
    when: p(?__x)
    then: q(?__x)
