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
  in_an_expression:
    when: let ?n = abs(count(on(_, _))) + 1
    then: n(?n)
  group_only_in_a_not:
    when:
      - block(?t)
      - let ?n = count(block(?b), not on(?b, ?t))
    then: free(?t, ?n)
  unknown_inside:
    when: let ?n = count(r(?a, _))
    then: degree(?a, ?n)
  min_of_truth:
    when: let ?m = min(?x == ?x | on(?x, _))
    then: m(?m)
updates:
  aggregate_in_update:
    on: seen(?o)
    when: let ?n = count(on(_, ?o))
    do: create block(?o)
