version: 1
# A parameter that only an alternative of 'else:' uses is used: no warning.
predicates:
  level: {args: [symbol, number], key: 1}
  known: [symbol]
events:
  seen: [symbol]
params:
  start: 50
updates:
  raise:
    on: seen(?o)
    when: known(?o)
    do: level(?o) += 10
    else:
      - do:
          - create known(?o)
          - level(?o) = $start
