version: 1
predicates:
  gap: {args: [symbol, number], key: 1}
params:
  near_distance: 0.03
rules:
  near:
    when:
      - gap(?o, ?d)
      - ?d < $near_distance
    then: near(?o)
