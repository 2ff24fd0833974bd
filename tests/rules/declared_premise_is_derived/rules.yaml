version: 1
predicates:
  block: [symbol]
  on: [symbol, symbol]
rules:
  stacked:
    when: block(?b)
    then: on(?b, table)
