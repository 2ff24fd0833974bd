version: 1
predicates:
  block: [symbol]
  confidence: {args: [symbol, number], key: 1}
events:
  seen: [symbol]
  missed: [symbol]
params:
  gain: 10
  loss: 5
rules:
  known:
    when: confidence(?o, ?c)
    then: known(?o)
updates:
  raise:
    on: block(?o)
    do:
      - confidence(?o) += $gain
