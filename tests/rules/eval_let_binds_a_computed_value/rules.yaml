version: 1
predicates:
  block: [symbol]
  pose: {args: [symbol, number, number, number], key: 1}
params:
  side: 0.05
  tolerance: 0.01
  high: 0.04
rules:
  top_height:
    when:
      - pose(?b, _, _, ?z)
      - let ?top = ?z + $side
      - ?top > $high + $tolerance
    then: tall(?b, ?top)
