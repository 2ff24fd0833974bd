// The tabletop domain's built-in functions, for rule files: the geometry of kb/geometry.h over
// flat number arguments (a rule passes a box as its centre, quaternion and extents).
#pragma once

#include "scenekb/engine/builtins.h"

namespace scenekb::kb {

/// Registers, in `builtins`:
///
///   box_bottom(z, qw, qx, qy, qz, ex, ey, ez), box_top(...)   lowest / highest z of a box
///   footprint_overlap(A, B)   A, B each: x, y, qw, qx, qy, qz, ex, ey, ez (18 arguments);
///                             the overlap of their footprints over the smaller one, 0..1
///   footprint_gap(A, B)       the distance between the footprints (0 if they overlap)
///   in_box(px, py, pz, x, y, z, qw, qx, qy, qz, ex, ey, ez)   1 if the point is in the box
///   in_view(px, py, pz, cx, cy, cz, cqw, cqx, cqy, cqz, hfov_deg, vfov_deg, margin_deg,
///           near, far)        1 if the point is in the camera's (narrowed) field of view
///
/// Frames: the table frame, metres, z up; quaternions [w, x, y, z] (normalised here; a zero
/// one is an error); extents are full edge lengths, >= 0. Every function is pure: its value
/// depends on its arguments only, as truth maintenance requires. A symbol, a negative extent
/// or a zero quaternion is a BuiltinError (the rule's test counts as false and is reported).
void add_geometry(engine::Builtins& builtins);

}  // namespace scenekb::kb
