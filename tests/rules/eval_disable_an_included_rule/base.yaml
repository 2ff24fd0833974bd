version: 1
predicates:
  block: [symbol]
  pose: {args: [symbol, number, number, number], key: 1}
params:
  side: 0.05
  tolerance: 0.01
rules:
  on_table:
    when:
      - pose(?b, _, _, ?z)
      - abs(?z) < $tolerance
    then: onTable(?b)
  on_top_of:
    when:
      - pose(?a, ?xa, ?ya, ?za)
      - pose(?b, ?xb, ?yb, ?zb)
      - ?a != ?b
      - abs(?za - ?zb - $side) < $tolerance
      - abs(?xa - ?xb) < $side and abs(?ya - ?yb) < $side
    then: on(?a, ?b)
  stable_on_table:
    when: onTable(?b)
    then: stable(?b)
  stable_on_stable:
    when:
      - on(?a, ?b)
      - stable(?b)
    then: stable(?a)
  visible:
    when:
      - block(?b)
      - not on(_, ?b)
    then: visible(?b)
