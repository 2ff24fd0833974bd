version: 1
predicates:
  block: [symbol]
  confidence: {args: [symbol, number], key: 1}
events:
  seen: [symbol]
  missed: [symbol]
params:
  gain: 10
  loss: 5
rules:
  known:
    when: confidence(?o, ?c)
    then: known(?o)
updates:
  seen_raises_confidence:
    on: seen(?o)
    do:
      - confidence(?o) += $gain
      - clamp confidence(?o) between 0 and 100
  missed_lowers_confidence:
    on: missed(?o)
    when:
      - confidence(?o, ?c)
      - ?c > $loss
    do:
      - confidence(?o) -= $loss
  missed_forgets_a_faint_object:
    on: missed(?o)
    when:
      - confidence(?o, ?c)
      - ?c <= $loss
    do:
      - forget confidence(?o, _)
      - forget block(?o)
