version: 1
predicates:
  block: [symbol]
  label: [symbol, any]
  value: [any]
rules:
  labelled:
    when: label(?b, ?l)
    then: named(?b)
