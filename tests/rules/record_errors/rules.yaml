version: 1
types:
  point: [x: number, y: number, z: number]
  quaternion: [w: number, x: number, y: number, z: number]
  ring: [next: loop]
  loop: [back: ring]
  size3: [x: number, y: numbr, z: number]
  box: {of: [pose, extents]}
  broken: {of: [block]}
predicates:
  block: [symbol]
  pose: {args: [id: symbol, at: point, rotation: quaternion], key: 1}
  extents: {args: [id: symbol, x: number, y: number, z: number], key: 1}
  place: {args: [id: symbol, at: pint], key: 1}
events:
  seen: [object: symbol, at: point]
rules:
  unknown_field:
    when: pose(?a, place=?p)
    then: r1(?a)
  given_twice:
    when: pose(?a, at=?p, at=?q)
    then: r2(?a)
  in_order_after_a_name:
    when: pose(id=?a, ?p)
    then: r3(?a)
  record_as_a_number:
    when:
      - pose(?a, ?p, _)
      - ?p > 0
    then: r4(?a)
  no_such_field:
    when:
      - pose(?a, ?p, _)
      - ?p.w > 0
    then: r5(?a)
  a_number_has_no_fields:
    when:
      - block(?a)
      - ?a.x > 0
    then: r6(?a)
  record_where_a_number_goes:
    when:
      - pose(?a, ?p, ?q)
      - abs(?p.x - ?q.w) < pose(?a).at
    then: r7(?a)
  key_count:
    when:
      - block(?a)
      - extents(?a, ?a).x > 0
    then: r8(?a)
  two_types_for_one_variable:
    when:
      - pose(?a, ?p, ?p)
    then: r9(?a)
  named_arguments_of_a_derived_predicate:
    when: r1(id=?a)
    then: r10(?a)
updates:
  create_needs_every_field:
    on: seen(object=?o, at=?p)
    do: create pose(?o, at=?p)
