version: 1
predicates:
  block: [symbol]
  seen: [symbol]
events:
  tick: []
conditions:
  placed(?o):
    - block(?o)
    - seen(?o)
  loops(?o):
    - loops(?o)
  bad(3):
    - block(?o)
  twice(?a, ?a):
    - block(?a)
actions:
  forget_block(?o):
    - forget block(?o)
rules:
  wrong_count: r1(?o) if placed(?o, ?o)
  negated: r2(?o) if block(?o), not placed(?o)
  recursive: r3(?o) if block(?o), loops(?o)
updates:
  wrong_action_count:
    on: tick
    when: block(?o)
    do: forget_block(?o, ?o)
