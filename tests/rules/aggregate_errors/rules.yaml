version: 1
predicates:
  block: [symbol]
  on: [symbol, symbol]
  name: [symbol, symbol]
events:
  seen: [symbol]
rules:
  group_bound_outside_only:
    when:
      - block(?b)
      - let ?n = count(on(?x, _), ?x != ?b)
    then: above(?b, ?n)
  result_inside:
    when: let ?n = count(on(?n, _))
    then: counted(?n)
  nested:
    when: let ?n = count(block(?b), let ?m = count(on(?b, _)))
    then: nested(?n)
  sum_of_names:
    when: let ?s = sum(?nm | name(_, ?nm))
    then: total(?s)
  choice_unbound:
    when: let ?o = argmin(?q, ?x | on(?x, _))
    then: chosen(?o)
  missing_bar:
    when: let ?s = sum(?x, on(?x, _))
    then: s(?s)
  grows:
    when: let ?n = count(size(?m))
    then: size(?n)
updates:
  aggregate_in_update:
    on: seen(?o)
    when: let ?n = count(on(_, ?o))
    do: create block(?o)
