version: 1
predicates:
  link: [symbol, symbol]
rules:
  reach:
    when: link(?a, ?b)
    then: reach(?a, ?b)
  reach_further:
    when:
      - reach(?a, ?b)
      - link(?b, ?c)
      - not blocked(?c)
    then: reach(?a, ?c)
  blocked:
    when:
      - reach(?a, ?c)
      - link(?c, ?a)
    then: blocked(?a)
