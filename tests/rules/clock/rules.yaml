version: 1
# "Unseen for more than $forget_after seconds" with the clock: every event with a time sets
# now(t) before its updates are matched.
predicates:
  last_seen: {args: [symbol, number], key: 1}
  in_scene: [symbol]
events:
  seen: [symbol]
  tick: []
params:
  forget_after: 2.0
rules:
  stale:
    when:
      - in_scene(?o)
      - last_seen(?o, ?ts)
      - now(?t)
      - ?t - ?ts > $forget_after
    then: stale(?o)
updates:
  seen_now:
    on: seen(?o)
    when: now(?t)
    do:
      - last_seen(?o) = ?t
      - create in_scene(?o)
  forget_stale:
    on: tick
    when: stale(?o)
    do: forget in_scene(?o)
