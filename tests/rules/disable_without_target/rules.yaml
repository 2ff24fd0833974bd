version: 1
predicates:
  block: [symbol]
rules:
  visible:
    when: block(?b)
    then: visible(?b)
  floating:
    disable: true
updates:
  forget_it:
    disable: true
