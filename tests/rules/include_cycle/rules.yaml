version: 1
include: other.yaml
predicates:
  block: [symbol]
