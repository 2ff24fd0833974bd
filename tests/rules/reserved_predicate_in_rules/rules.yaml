version: 1
predicates:
  block: [symbol]
  __hidden: [symbol]
rules:
  sneaky:
    when: block(?b)
    then: __derived(?b)
