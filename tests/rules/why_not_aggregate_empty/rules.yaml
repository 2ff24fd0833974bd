version: 1
predicates:
  on: [symbol, symbol]
rules:
  load:
    when: let ?n = count(on(_, ?b))
    then: load(?b, ?n)
