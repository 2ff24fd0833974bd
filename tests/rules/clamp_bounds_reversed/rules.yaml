version: 1
predicates:
  confidence: {args: [symbol, number], key: 1}
events:
  seen: [symbol]
params:
  low: 0
updates:
  seen_raises:
    on: seen(?o)
    when: confidence(?o, ?c)
    do:
      - confidence(?o) += 10
      - clamp confidence(?o) between 100 and $low
