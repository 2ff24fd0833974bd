version: 1
# Two updates change one attribute on one event: each applies to the value the one before
# it left, in the order written (50 - 20 - 1 = 29); an assignment replaces the value.
predicates:
  confidence: {args: [symbol, number], key: 1}
events:
  tick: []
updates:
  decay:
    on: tick
    when: confidence(?o, _)
    do: confidence(?o) -= 20
  extra_decay:
    on: tick
    when: confidence(?o, _)
    do:
      - confidence(?o) -= 1
      - clamp confidence(?o) between 0 and 100
  reset_b:
    on: tick
    do: confidence(b) = 7
