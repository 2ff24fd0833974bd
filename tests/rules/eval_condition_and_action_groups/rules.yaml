version: 1
# Groups of conditions and of actions, used as one item; new ?obj given to a group.
predicates:
  object: [symbol]
  in_scene: [symbol]
  last_seen: {args: [symbol, number], key: 1}
  confidence: {args: [symbol, number], key: 1}
events:
  tick: []
  spawn: []
params:
  grace: 0.5
conditions:
  unseen(?o, ?c):
    - in_scene(?o)
    - last_seen(?o, ?ts)
    - now(?t)
    - ?t - ?ts > $grace
    - confidence(?o, ?c)
actions:
  forget_object(?o):
    - forget object(?o)
    - forget in_scene(?o)
    - forget last_seen(?o, _)
    - forget confidence(?o, _)
  add_object(?o, ?t):
    - create object(?o)
    - create in_scene(?o)
    - last_seen(?o) = ?t
    - confidence(?o) = 50
rules:
  faint: faint(?o) if unseen(?o, ?c), ?c < 20
  how_many: count_unseen(?n) if let ?n = count(unseen(?o, _))
updates:
  decay:
    on: tick
    when: unseen(?o, ?c)
    do: confidence(?o) -= 10
  forget_faint:
    on: tick
    when:
      - unseen(?o, ?c)
      - ?c <= 10
    do: forget_object(?o)
  spawn:
    on: spawn
    when: now(?t)
    do: add_object(new ?obj, ?t)
