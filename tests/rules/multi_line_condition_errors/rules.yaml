version: 1
# A condition over several lines (continued, or a folded block): each error on its own line.
predicates:
  pose: {args: [symbol, number], key: 1}
rules:
  far:
    when:
      - pose(?a, ?x)
      - let ?m = max(?d | pose(?b, ?y),
          let ?d = abs(?x - ?y),
          ?d < $limt)
    then: far(?a, ?m)
  folded:
    when: >-
      pose(?a, ?x) and
      ?x > $other
    then: folded(?a)
