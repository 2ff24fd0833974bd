version: 1
# A count or sum over a group that the rest of the rule binds is 0 for a group with no
# solution: every block has a load, the top one 0. (A group only the aggregate binds has no
# value when it has no solution: there is nothing to count it for.)
predicates:
  block: [symbol]
  on: [symbol, symbol]
  weight: {args: [symbol, number], key: 1}
rules:
  load:
    when:
      - block(?b)
      - let ?n = count(on(_, ?b))
    then: load(?b, ?n)
  carried:
    when:
      - block(?b)
      - let ?w = sum(?x | on(?a, ?b), weight(?a, ?x))
    then: carried(?b, ?w)
  supports:
    when: let ?n = count(on(_, ?b))
    then: supports(?b, ?n)
