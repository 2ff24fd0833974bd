version: 1
predicates:
  block: [symbol]
  pose: {args: [symbol, number, number, number], key: 1}
params:
  side: 0.05
  tolerance: 0.01
rules:
  a:
    when: [pose(?b, _, _, ?z)
    then: onTable(?b)
