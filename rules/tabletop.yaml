version: 1
# The tabletop world model (Inceoglu et al., "World Modeling for Tabletop Object
# Construction"), as rules: relations from geometry, the field of view, the occlusion and
# segmentation exemptions, confidence, and semi-closed-world identity. Every tolerance is a
# parameter. docs/world-model.md explains each rule in the paper's terms.
#
# The scenarios it is tested on: kb/test/world_model_test.cpp, cli/test/replay_test.cpp and
# tests/rules/tabletop_*.
#
# Frames: the table frame, metres, z up, the table top at z = 0; quaternions [w, x, y, z].

# The scene's relations, as WorldModel::relations(), the JSON export and `scenekb replay`
# report them. A relation added below is reported once it is named here.
export: [on, onTable, near]

predicates:
  object: [id: symbol]      # every object the model knows, in the scene or remembered
  in_scene: [id: symbol]    # believed to be on the table now
  remembered: [id: symbol]  # known, but not in the scene (it left it)
  type: {args: [id: symbol, type: symbol], key: 1}
  color: {args: [id: symbol, color: symbol], key: 1}
  size: {args: [id: symbol, size: symbol], key: 1}
  pose: {args: [id: symbol, at: point, rotation: quaternion], key: 1}
  extents: {args: [id: symbol, size: dimensions], key: 1}
  confidence: {args: [id: symbol, value: number], key: 1}
  # Last recognised or found in a segment.
  last_seen: {args: [id: symbol, t: number], key: 1}
  # Entered the scene or last become expected (after being out of view, covered or held):
  # the clock of unseen confidence decay starts at the later of this and last_seen.
  expected_since: {args: [id: symbol, t: number], key: 1}
  # The latest unknown object (a segment nothing explained) that a recognition showed to be
  # this object: one per object, however often it is put back (each put-back makes an
  # unknown object first), so that the KB follows the scene and not its history.
  resolved_from: {args: [id: symbol, unknown: symbol], key: 1}
  camera: {args: [at: point, rotation: quaternion, hfov: number, vfov: number], key: 0}
  # The robot's own state, from its actions (WorldModel::act).
  holding: [id: symbol]     # in the gripper: out of the scene, in no relation
  # The latest place action's effect, kept until the next action on the object: where the
  # robot put it (`table` or the object it put it on) and when. Perception then confirms or
  # refutes it (placement_confirmed, placement_refuted).
  placed: {args: [id: symbol, on: symbol, t: number], key: 1}

events:
  # source, type, color, size, position (3), orientation (4), extents (3), similarity
  recognition: [source: symbol, type: symbol, color: symbol, size: symbol, at: point,
                rotation: quaternion, extents: dimensions, similarity: number]
  # centroid (3), orientation (4), extents (3), points, hsv (3)
  segment: [at: point, rotation: quaternion, extents: dimensions, points: number,
            hsv: hsv]
  # position (3), orientation (4), field of view in degrees (horizontal, vertical)
  camera_moved: [at: point, rotation: quaternion, hfov: number, vfov: number]
  tick: []
  # The robot's actions (WorldModel::act; docs/world-model.md "Actions"), fired with source
  # `action`: grasp an object; put the held one on another, or on the table at (x, y).
  pick: [id: symbol]
  place_on: [id: symbol, on: symbol]
  place_on_table: [id: symbol, x: number, y: number]

params:
  # Relations.
  table_tolerance: 0.01     # a bottom this close to z = 0 rests on the table
  contact_tolerance: 0.01   # a bottom this close to another's top rests on it
  min_overlap: 0.2          # of the smaller footprint, for `on`
  support_gap: 0.04         # an unsupported object is on the highest object this far below it
  near_distance: 0.03       # footprints this close are near
  level_tolerance: 0.02     # ... when their bottoms are this close in height
  reach: 0.2                # objects farther apart than this in x or y are not compared at
                            # all: it keeps the cost of a change to the objects around it, not
                            # to the whole KB. It must exceed the footprint diagonal of the
                            # largest object plus near_distance (0.2: objects up to 12 cm)
  # Field of view: narrower than the camera's, so that objects at the edge are not expected.
  view_margin_deg: 5.0
  view_near: 0.3
  view_far: 2.0
  # Recognition and identity.
  min_similarity: 0.95      # the paper's LINE-MOD threshold
  match_radius: 0.04        # a recognition this close to an object in the scene is it
  match_color: 1            # 1: a remembered object must have the recognised colour
  match_size: 1             # 1: ... and size (the type always counts)
  placement_radius: 0.15    # a recognition this close to where the robot put an object of
                            # its kind, not yet seen there, is that object, moved (it fell,
                            # slid, was knocked): the observation wins over the action
  # Confidence, 0..100.
  initial_confidence: 50
  gain: 10                  # per consistent recognition
  decay: 10                 # per tick while expected and unseen
  unseen_grace: 0.5         # seconds unseen (and unsegmented) before the confidence decays
  # Unknown objects.
  min_segment_points: 200   # a segment this large that no object explains is an unknown object
  segment_overlap: 0.5      # of the smaller footprint, for a segment to show an object

rules:
  # --- Relations, from oriented boxes --------------------------------------------------------
  on_table:
    when:
      - in_scene(?o)
      - pose(?o, _, _, ?z, ?qw, ?qx, ?qy, ?qz)
      - extents(?o, ?ex, ?ey, ?ez)
      - abs(box_bottom(?z, ?qw, ?qx, ?qy, ?qz, ?ex, ?ey, ?ez)) < $table_tolerance
    then: onTable(?o)
  # Contact: a's bottom at b's top, over a share of the smaller footprint.
  rests_on:
    when:
      - pose(?a, ?xa, ?ya, ?za, ?qwa, ?qxa, ?qya, ?qza)
      - pose(?b, ?xb, ?yb, ?zb, ?qwb, ?qxb, ?qyb, ?qzb)
      - abs(?xa - ?xb) < $reach
      - abs(?ya - ?yb) < $reach
      - ?a != ?b
      - in_scene(?a)
      - in_scene(?b)
      - extents(?a, ?exa, ?eya, ?eza)
      - extents(?b, ?exb, ?eyb, ?ezb)
      - abs(box_bottom(?za, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza) - box_top(?zb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb)) < $contact_tolerance
      - footprint_overlap(?xa, ?ya, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza, ?xb, ?yb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb) > $min_overlap
    then: rests_on(?a, ?b)
  on:
    when: rests_on(?a, ?b)
    then: on(?a, ?b)
  # Support: nothing hangs in the air. An object on neither the table nor anything by contact
  # is on the highest object below it whose footprint meets its own. Seen boxes fall short of
  # the contact where the camera cannot see: an upper box that overhangs hides the top of the
  # one below, and a lower box mostly covered shows a sliver of its footprint.
  supported:
    when:
      - in_scene(?a)
      - not onTable(?a)
      - not rests_on(?a, _)
      - let ?b = argmax(?c, ?top | pose(?a, ?xa, ?ya, ?za, ?qwa, ?qxa, ?qya, ?qza), extents(?a, ?exa, ?eya, ?eza), pose(?c, ?xc, ?yc, ?zc, ?qwc, ?qxc, ?qyc, ?qzc), abs(?xa - ?xc) < $reach, abs(?ya - ?yc) < $reach, ?a != ?c, in_scene(?c), extents(?c, ?exc, ?eyc, ?ezc), let ?top = box_top(?zc, ?qwc, ?qxc, ?qyc, ?qzc, ?exc, ?eyc, ?ezc), let ?bottom = box_bottom(?za, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza), ?top < ?bottom + $contact_tolerance, ?bottom - ?top < $support_gap, footprint_gap(?xa, ?ya, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza, ?xc, ?yc, ?qwc, ?qxc, ?qyc, ?qzc, ?exc, ?eyc, ?ezc) < $near_distance)
    then: on(?a, ?b)
  near:
    when:
      - pose(?a, ?xa, ?ya, ?za, ?qwa, ?qxa, ?qya, ?qza)
      - pose(?b, ?xb, ?yb, ?zb, ?qwb, ?qxb, ?qyb, ?qzb)
      - abs(?xa - ?xb) < $reach
      - abs(?ya - ?yb) < $reach
      - ?a != ?b
      - in_scene(?a)
      - in_scene(?b)
      - extents(?a, ?exa, ?eya, ?eza)
      - extents(?b, ?exb, ?eyb, ?ezb)
      - abs(box_bottom(?za, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza) - box_bottom(?zb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb)) < $level_tolerance
      - footprint_gap(?xa, ?ya, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza, ?xb, ?yb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb) < $near_distance
    then: near(?a, ?b)

  # --- What the camera should see ------------------------------------------------------------
  in_view:
    when:
      - in_scene(?o)
      - pose(?o, ?x, ?y, ?z, _, _, _, _)
      - camera(?cx, ?cy, ?cz, ?cqw, ?cqx, ?cqy, ?cqz, ?hfov, ?vfov)
      - in_view(?x, ?y, ?z, ?cx, ?cy, ?cz, ?cqw, ?cqx, ?cqy, ?cqz, ?hfov, ?vfov, $view_margin_deg, $view_near, $view_far)
    then: inView(?o)
  # The occlusion exemption: an object under another is not expected to be recognised.
  occluded:
    when: on(_, ?o)
    then: occluded(?o)
  # Expected to be recognised: in view and not covered. (The segmentation exemption is the
  # update `segment_counts_as_detection` below.)
  expected:
    when:
      - inView(?o)
      - not occluded(?o)
    then: expected(?o)

  # --- Identity, during a recognition (paper, Algorithm 1, corrected) ------------------------
  # The nearest object in the scene of the recognised type whose colour and size do not
  # contradict the recognition's (`unknown` contradicts nothing).
  same_in_scene:
    when: let ?o = argmin(?c, ?d | recognition(_, ?type, ?color, ?size, ?x, ?y, ?z, _, _, _, _, _, _, _, ?sim), ?sim >= $min_similarity, pose(?c, ?cx, ?cy, ?cz, _, _, _, _), abs(?x - ?cx) < $match_radius, abs(?y - ?cy) < $match_radius, in_scene(?c), type(?c, ?type), color(?c, ?cc), ?cc == ?color or ?cc == unknown or ?color == unknown, size(?c, ?cs), ?cs == ?size or ?cs == unknown or ?size == unknown, let ?d = hypot(?x - ?cx, ?y - ?cy, ?z - ?cz), ?d < $match_radius)
    then: same_in_scene(?o)
  # The nearest unknown object (a segment nothing explained) at the recognition: what the
  # recognition resolves.
  unknown_here:
    when: let ?o = argmin(?c, ?d | recognition(_, _, _, _, ?x, ?y, ?z, _, _, _, _, _, _, _, ?sim), ?sim >= $min_similarity, pose(?c, ?cx, ?cy, ?cz, _, _, _, _), abs(?x - ?cx) < $match_radius, abs(?y - ?cy) < $match_radius, in_scene(?c), type(?c, unknown), let ?d = hypot(?x - ?cx, ?y - ?cy, ?z - ?cz), ?d < $match_radius)
    then: unknown_here(?o)
  # Else an object the robot put down and nothing has seen there since, of the recognised
  # type, colour and size, near where it was put: it is that object, not where the action
  # said (placement_refuted follows).
  moved_since_placed:
    when: let ?o = argmin(?c, ?d | recognition(_, ?type, ?color, ?size, ?x, ?y, ?z, _, _, _, _, _, _, _, ?sim), ?sim >= $min_similarity, placed(?c, _, _), not placement_confirmed(?c, _), in_scene(?c), type(?c, ?type), color(?c, ?color), size(?c, ?size), pose(?c, ?cx, ?cy, ?cz, _, _, _, _), let ?d = hypot(?x - ?cx, ?y - ?cy, ?z - ?cz), ?d < $placement_radius)
    then: moved_since_placed(?o)
  # Else a remembered object (out of the scene) whose attributes match (`unknown`, on either
  # side, matches anything): of those, the one last seen nearest.
  same_remembered:
    when: let ?o = argmin(?c, ?d | recognition(_, ?type, ?color, ?size, ?x, ?y, ?z, _, _, _, _, _, _, _, ?sim), ?sim >= $min_similarity, remembered(?c), type(?c, ?type), color(?c, ?cc), $match_color == 0 or ?cc == ?color or ?cc == unknown or ?color == unknown, size(?c, ?cs), $match_size == 0 or ?cs == ?size or ?cs == unknown or ?size == unknown, pose(?c, ?cx, ?cy, ?cz, _, _, _, _), let ?d = hypot(?x - ?cx, ?y - ?cy, ?z - ?cz))
    then: same_remembered(?o)
  # The known object a recognition is, in the scene or remembered (what an unknown object
  # where it is gives way to).
  known_here: known_here(?o) if same_in_scene(?o)
  remembered_here:
    when:
      - same_remembered(?o)
      - not same_in_scene(_)
    then: known_here(?o)
  # How much an expected object left unseen loses at a tick: the policy, one rule to replace.
  decay_step: decay_step(?o, $decay) if expected(?o)

  # --- For planners: the blocks-world state -------------------------------------------------
  # Nothing on it (and not in the gripper: a held object is not in the scene).
  clear:
    when:
      - in_scene(?o)
      - not on(_, ?o)
    then: clear(?o)
  hand_empty:
    when: not holding(_)
    then: handempty
  # In the scene, but on neither the table nor anything: its support was taken away (the
  # block under it picked, or knocked off) and nothing has seen it fall yet.
  unsupported:
    when:
      - in_scene(?o)
      - not onTable(?o)
      - not on(?o, _)
    then: unsupported(?o)
  # An action's effect that perception has confirmed: the object is where the robot put it,
  # and was seen (recognised, or in a segment) after it was put there.
  placement_confirmed_on:
    when:
      - placed(?o, ?b, ?t)
      - on(?o, ?b)
      - last_seen(?o, ?s)
      - ?s > ?t
    then: placement_confirmed(?o, ?b)
  placement_confirmed_on_table:
    when:
      - placed(?o, table, ?t)
      - onTable(?o)
      - last_seen(?o, ?s)
      - ?s > ?t
    then: placement_confirmed(?o, table)
  # ... or refuted: the object is no longer where the robot put it (an observation moved it,
  # or it went unseen until it left the scene). The observation wins: the pose is perception's.
  placement_refuted_on:
    when:
      - placed(?o, ?b, _)
      - ?b != table
      - not on(?o, ?b)
    then: placement_refuted(?o, ?b)
  placement_refuted_on_table:
    when:
      - placed(?o, table, _)
      - not onTable(?o)
    then: placement_refuted(?o, table)

updates:
  camera:
    on: camera_moved(?x, ?y, ?z, ?qw, ?qx, ?qy, ?qz, ?hfov, ?vfov)
    do: create camera(?x, ?y, ?z, ?qw, ?qx, ?qy, ?qz, ?hfov, ?vfov)

  recognised:
    on: recognition(type=?type, color=?color, size=?size, at=?p, rotation=?r, extents=?e, similarity=?sim)
    when:
      - same_in_scene(?o)
      - now(?t)
    do:
      - type(?o) = ?type
      - create pose(?o, ?p, ?r)
      - create extents(?o, ?e)
      - confidence(?o) += $gain
      - clamp confidence(?o) between 0 and 100
      - last_seen(?o) = ?t
    else:
      - when:
          - same_remembered(?o)
          - now(?t)
        do:
          - forget remembered(?o)
          - create in_scene(?o)
          - create pose(?o, ?p, ?r)
          - create extents(?o, ?e)
          - confidence(?o) = $initial_confidence
          - last_seen(?o) = ?t
          - expected_since(?o) = ?t
      - when:
          - unknown_here(?o)
          - now(?t)
        do:
          - type(?o) = ?type
          - color(?o) = ?color
          - size(?o) = ?size
          - create pose(?o, ?p, ?r)
          - create extents(?o, ?e)
          - confidence(?o) += $gain
          - clamp confidence(?o) between 0 and 100
          - last_seen(?o) = ?t
      - when:
          - ?sim >= $min_similarity
          - not moved_since_placed(_)
          - now(?t)
        do: new_object(new ?obj, ?type, ?color, ?size, ?p, ?r, ?e, ?t)

  # A recognition of an object the robot put down, near where it was put but not there (it
  # fell, slid, was knocked): the observation wins, the action's pose goes.
  recognised_where_placed:
    on: recognition(at=?p, rotation=?r, extents=?e)
    when:
      - moved_since_placed(?o)
      - not same_in_scene(_)
      - not same_remembered(_)
      - not unknown_here(_)
      - now(?t)
    do:
      - create pose(?o, ?p, ?r)
      - create extents(?o, ?e)
      - confidence(?o) += $gain
      - clamp confidence(?o) between 0 and 100
      - last_seen(?o) = ?t

  # A recognition also names what was not known of the object it is: its colour (`linemod`
  # without HS reports `unknown`) and its size.
  recognition_names_the_color:
    on: recognition(_, _, ?color, _, _, _, _, _, _, _, _, _, _, _, _)
    when:
      - same_in_scene(?o)
      - color(?o, unknown)
      - ?color != unknown
    do: color(?o) = ?color
  recognition_names_the_size:
    on: recognition(_, _, _, ?size, _, _, _, _, _, _, _, _, _, _, _)
    when:
      - same_in_scene(?o)
      - size(?o, unknown)
      - ?size != unknown
    do: size(?o) = ?size
  # A recognition of a known object (in the scene, or remembered) where an unknown one
  # stands: the unknown object was that object, seen by its segment first (put back, or
  # pushed off its old place), and gives way to it.
  unknown_gives_way:
    on: recognition(_, _, _, _, _, _, _, _, _, _, _, _, _, _, _)
    when:
      - known_here(?r)
      - unknown_here(?o)
    do:
      - create resolved_from(?r, ?o)
      - forget_object(?o)

  # The segmentation exemption (paper, Algorithm 2): an object that a segment shows counts as
  # detected, so it does not lose confidence, even if no recognition found it. The paper
  # tests the object's centre against the segment; here the segment's box must share most
  # of its footprint with the object's (of the smaller of the two) and overlap it in height
  # (by the contact tolerance, or half the thinner box: a face seen edge-on is thin),
  # because what the camera sees of a covered block is a sliver (the front face of a lower
  # layer, the top face of a block behind another) whose box seldom holds the centre. The
  # object's footprint is grown by the contact tolerance on every side: a sliver lies on
  # the object's face, half of it outside the box, and would share only half its own
  # footprint (a touching neighbour's segment shares a strip that wide, a fifth of a 5 cm
  # block's). A
  # large segment that explains no object in the scene is an unknown object, with an id of
  # its own, in relations like any other, until a recognition says what it is.
  segment_counts_as_detection:
    on: segment(?x, ?y, ?z, ?qw, ?qx, ?qy, ?qz, ?ex, ?ey, ?ez, ?points, ?h, ?s, ?v)
    when:
      - pose(?o, ?ox, ?oy, ?oz, ?oqw, ?oqx, ?oqy, ?oqz)
      - abs(?ox - ?x) < $reach
      - abs(?oy - ?y) < $reach
      - in_scene(?o)
      - extents(?o, ?oex, ?oey, ?oez)
      - footprint_overlap(?x, ?y, ?qw, ?qx, ?qy, ?qz, ?ex, ?ey, ?ez, ?ox, ?oy, ?oqw, ?oqx, ?oqy, ?oqz, ?oex + 2 * $contact_tolerance, ?oey + 2 * $contact_tolerance, ?oez) > $segment_overlap
      - let ?shared = min(box_top(?z, ?qw, ?qx, ?qy, ?qz, ?ex, ?ey, ?ez), box_top(?oz, ?oqw, ?oqx, ?oqy, ?oqz, ?oex, ?oey, ?oez)) - max(box_bottom(?z, ?qw, ?qx, ?qy, ?qz, ?ex, ?ey, ?ez), box_bottom(?oz, ?oqw, ?oqx, ?oqy, ?oqz, ?oex, ?oey, ?oez))
      - ?shared > min($contact_tolerance, 0.5 * min(?ez, ?oez))
      - now(?t)
    do: last_seen(?o) = ?t
    else:
      # Only in the (narrowed) field of view, where an object that goes is missed and decays.
      - when:
          - ?points >= $min_segment_points
          - camera(?cx, ?cy, ?cz, ?cqw, ?cqx, ?cqy, ?cqz, ?hfov, ?vfov)
          - in_view(?x, ?y, ?z, ?cx, ?cy, ?cz, ?cqw, ?cqx, ?cqy, ?cqz, ?hfov, ?vfov, $view_margin_deg, $view_near, $view_far)
          - now(?t)
        do:
          - create object(new ?obj)
          - create in_scene(?obj)
          - type(?obj) = unknown
          - color(?obj) = unknown
          - size(?obj) = unknown
          - create pose(?obj, ?x, ?y, ?z, ?qw, ?qx, ?qy, ?qz)
          - create extents(?obj, ?ex, ?ey, ?ez)
          - confidence(?obj) = $initial_confidence
          - last_seen(?obj) = ?t
          - expected_since(?obj) = ?t

  # While an object is not expected (out of view, covered), its absence is no evidence: its
  # clock starts again when it becomes expected, so it loses confidence only if it then stays
  # unseen for the grace time. (Triggered by the change, not checked at every tick: a tick
  # costs what is expected, not what the KB holds.)
  expected_again_restarts_the_clock:
    on: +expected(?o)
    when: now(?t)
    do: expected_since(?o) = ?t
  unseen_loses_confidence:
    on: tick
    when:
      - unseen_too_long(?o, ?c, ?d)
      - ?c > ?d
    do: confidence(?o) -= ?d
  unseen_leaves_the_scene:
    on: tick
    when:
      - unseen_too_long(?o, ?c, ?d)
      - ?c <= ?d
      - not type(?o, unknown)
    do:
      - confidence(?o) = 0
      - forget in_scene(?o)
      - create remembered(?o)
  # An unknown object that goes was never identified: nothing to remember it by.
  unseen_unknown_is_forgotten:
    on: tick
    when:
      - unseen_too_long(?o, ?c, ?d)
      - ?c <= ?d
      - type(?o, unknown)
    do: forget_object(?o)

  # --- The robot's actions: effects as premises, with the action as their provenance --------
  # Grasping a clear object takes it out of the scene (its relations cascade away) and into
  # the empty gripper. (A block with another on it cannot be taken from under it.)
  pick_takes_it_out_of_the_scene:
    on: pick(?o)
    when:
      - clear(?o)
      - not holding(_)
    do:
      - forget in_scene(?o)
      - create holding(?o)
      - forget placed(?o, _, _)
  # Putting it on another object: its box resting on the other's top, centred, turned as it.
  place_on_sets_the_pose:
    on: place_on(?o, ?b)
    when:
      - holding(?o)
      - in_scene(?b)
      - pose(?b, ?x, ?y, ?z, ?qw, ?qx, ?qy, ?qz)
      - extents(?b, ?bx, ?by, ?bz)
      - extents(?o, _, _, ?ez)
      - now(?t)
    do:
      - forget holding(?o)
      - create in_scene(?o)
      - create pose(?o, ?x, ?y, box_top(?z, ?qw, ?qx, ?qy, ?qz, ?bx, ?by, ?bz) + ?ez / 2, ?qw, ?qx, ?qy, ?qz)
      - create placed(?o, ?b, ?t)
  place_on_table_sets_the_pose:
    on: place_on_table(?o, ?x, ?y)
    when:
      - holding(?o)
      - extents(?o, _, _, ?ez)
      - now(?t)
    do:
      - forget holding(?o)
      - create in_scene(?o)
      - create pose(?o, ?x, ?y, ?ez / 2, 1, 0, 0, 0)
      - create placed(?o, table, ?t)

# Groups used above as one item.
conditions:
  # Expected, and unseen (not recognised, no segment) for longer than the grace time: ?c is its
  # confidence, ?d what it loses now (decay_step).
  unseen_too_long(?o, ?c, ?d):
    - expected(?o)
    - last_seen(?o, ?ts)
    - expected_since(?o, ?te)
    - now(?t)
    - ?t - max(?ts, ?te) > $unseen_grace
    - confidence(?o, ?c)
    - decay_step(?o, ?d)
actions:
  # A new object in the scene, as a recognition shows it, at the initial confidence.
  new_object(?obj, ?type, ?color, ?size, ?p, ?r, ?e, ?t):
    - create object(?obj)
    - create in_scene(?obj)
    - type(?obj) = ?type
    - color(?obj) = ?color
    - size(?obj) = ?size
    - create pose(?obj, ?p, ?r)
    - create extents(?obj, ?e)
    - confidence(?obj) = $initial_confidence
    - last_seen(?obj) = ?t
    - expected_since(?obj) = ?t
  # Every fact of an object: it is no longer known at all.
  forget_object(?o):
    - forget object(?o)
    - forget in_scene(?o)
    - forget type(?o, _)
    - forget color(?o, _)
    - forget size(?o, _)
    - forget pose(?o, _, _)
    - forget extents(?o, _)
    - forget confidence(?o, _)
    - forget last_seen(?o, _)
    - forget expected_since(?o, _)
    - forget placed(?o, _, _)
    - forget holding(?o)

# The records the declarations above are made of (fields by name: pose(?o, at=?p), ?p.z), and
# box, the view the geometry built-ins take: box(?o) is an object's pose and extents, so
# footprint_gap(box(?a), box(?b)). `scenekb builtins` lists what each function takes.
types:
  point: [x: number, y: number, z: number]                   # metres, the table frame
  quaternion: [w: number, x: number, y: number, z: number]
  dimensions: [x: number, y: number, z: number]              # full edge lengths, metres
  hsv: [h: number, s: number, v: number]                     # degrees, 0..1, 0..1
  box: {of: [pose, extents]}
