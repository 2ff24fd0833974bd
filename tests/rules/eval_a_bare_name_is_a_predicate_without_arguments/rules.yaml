version: 1
# A predicate without arguments is written bare, in a head and in a condition alike.
predicates:
  holding: [id: symbol]
  block: [id: symbol]
rules:
  hand_empty:
    when: not holding(_)
    then: handempty
  can_grasp: can_grasp(?b) if block(?b), handempty
  busy: busy if not handempty
