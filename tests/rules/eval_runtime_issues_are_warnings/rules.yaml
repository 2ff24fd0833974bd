version: 1
predicates:
  size: [symbol, number]
  count: {args: [symbol, number], key: 1}
events:
  seen: [symbol]
rules:
  ratio:
    when:
      - size(?o, ?s)
      - let ?r = 10 / ?s
    then: ratio(?o, ?r)
  root:
    when:
      - size(?o, ?s)
      - sqrt(?s) > 1
    then: big(?o)
updates:
  counts:
    on: seen(?o)
    when: count(?o, ?n)
    do: count(?o) += 9223372036854775807
