version: 1
predicates:
  detection: [symbol]
  candidate: [symbol, symbol, number]
  on: [symbol, symbol]
  top: [symbol, number]
params:
  near: 0.05
rules:
  nearest:
    when:
      - detection(?d)
      - let ?o = argmin(?c, ?dist | candidate(?d, ?c, ?dist), ?dist < $near)
    then: nearest(?d, ?o)
  load:
    when: let ?n = count(on(_, ?b))
    then: load(?b, ?n)
  closest:
    when:
      - let ?m = min(?dist | candidate(?d, _, ?dist))
      - let ?two = min(?m, 2)
    then: closest(?d, ?m, ?two)
  tallest:
    when: let ?b = argmax(?o, ?z | top(?o, ?z))
    then: tallest(?b)
  total_height:
    when: let ?h = sum(?z | top(_, ?z))
    then: total_height(?h)
  first_name:
    when: let ?n = min(?o | top(?o, _))
    then: first_name(?n)
