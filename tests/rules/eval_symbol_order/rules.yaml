version: 1
predicates:
  heading: [symbol, number]
  candidate: [symbol, symbol]
params:
  quarter_turn: 1.5707963267948966
rules:
  faces_y:
    when:
      - heading(?o, ?theta)
      - abs(atan2(sin(?theta), cos(?theta)) - $quarter_turn) < 0.001
    then: faces_y(?o)
  ranks_before:
    when:
      - candidate(?detection, ?a)
      - candidate(?detection, ?b)
      - ?a < ?b
    then: ranks_before(?a, ?b)
