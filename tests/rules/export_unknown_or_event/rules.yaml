version: 1
predicates:
  block: [symbol]
events:
  seen: [symbol]
export: [visible, visibel, seen, block]
rules:
  visible:
    when: block(?b)
    then: visible(?b)
