version: 1
include: base.yaml
predicates:
  pose: [symbol, number, number]
