version: 1
# Named fields, records, attribute reads and views, with facts written positionally.
types:
  point: [x: number, y: number, z: number]
  quaternion: [w: number, x: number, y: number, z: number]
  dimensions: [x: number, y: number, z: number]
  box: {of: [pose, extents]}
predicates:
  pose: {args: [id: symbol, at: point, rotation: quaternion], key: 1}
  extents: {args: [id: symbol, size: dimensions], key: 1}
  confidence: {args: [id: symbol, value: number], key: 1}
  last_seen_at: {args: [id: symbol, at: point], key: 1}
events:
  seen: [object: symbol, at: point, similarity: number]
rules:
  # A field by name binds a record variable; its fields are read with '.'.
  raised:
    when:
      - pose(?a, at=?p)
      - ?p.z > 0.04
    then: raised(?a, ?p.z)
  # An attribute read in an expression: the pattern that reads it is implied.
  tall:
    when:
      - extents(?a, ?s)
      - ?s.z > 0.04
      - pose(?a).at.x < 1
      - confidence(?a) >= 40
    then: tall(?a)
  # A view passed to a built-in as one value: box(?a) is pose(?a) and extents(?a).
  apart:
    when:
      - pose(?a, _, _)
      - pose(?b, _, _)
      - ?a < ?b
      - let ?g = footprint_gap(box(?a), box(?b))
      - ?g > 0.01
    then: apart(?a, ?b, ?g)
  # Omitted fields are '_'.
  moved:
    when:
      - last_seen_at(?o, ?then)
      - distance(?then, pose(?o).at) > 0.02
    then: moved(?o)
updates:
  seen_raises_confidence:
    on: seen(object=?o, similarity=?s)
    when: ?s > 0.9
    do: confidence(?o) += 10
  seen_remembers_where:
    on: seen(?o, ?p, _)
    do: create last_seen_at(?o, at=?p)
