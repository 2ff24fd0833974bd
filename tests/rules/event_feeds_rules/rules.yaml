version: 1
# A sighting is matched to the nearest known object during the event itself: the rule
# `matched` reads the event, and the update that the event triggers reads `matched`.
predicates:
  object: [symbol]
  pose: {args: [symbol, number], key: 1}
  confidence: {args: [symbol, number], key: 1}
events:
  seen_at: [number]
params:
  radius: 0.05
rules:
  matched:
    when: let ?o = argmin(?c, ?d | seen_at(?x), pose(?c, ?p), let ?d = abs(?p - ?x), ?d < $radius)
    then: matched(?o)
updates:
  confirm:
    on: seen_at(?x)
    when: matched(?o)
    do:
      - confidence(?o) += 10
      - pose(?o) = ?x
