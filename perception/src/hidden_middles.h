// Amodal completion across an occluder: an object lying across a box hides the box's middle
// from the camera (its top under the object, its front face in the object's shadow), and the
// box is seen as two pieces, one each side: two segments, two KB objects, the object on top
// `on` one of them at most. Internal to perception/.
#pragma once

#include <vector>

#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

/// Joins two segments of `segments` (all of one frame) into one, described again from their
/// points, when they are the two ends of one box whose middle is hidden:
/// - their bottoms and their tops lie within `tolerance` of each other;
/// - in the first one's frame they are in line: across the line from one to the other, their
///   spans share at least `least_shared_span` of their union;
/// - a gap of at least 2 * `tolerance` lies between them along that line (touching blocks,
///   whose boxes meet, are not pieces of one);
/// - another segment lies over the gap: its footprint over part of the gap's (the rest may
///   be in its shadow), its bottom between the pieces' top less `tolerance` and that top
///   plus `occluder_gap` (a body lying on the hidden middle, its own underside hidden);
/// - no other segment stands in the gap: its bottom below the pieces' top less `tolerance`,
///   or its top no higher than theirs plus `tolerance` (a block between them, perhaps seen
///   by its top alone, as in a row going away from the camera);
/// - the camera does not see the gap empty: of the points of the gap's volume, sampled every
///   `step` metres, those it sees through or on the table are less than `free_share` of those
///   it sees at all (hidden, or on a surface).
/// Repeats while a pair joins; true if one did. A frame without intrinsics or not organized
/// is left as it is.
bool join_hidden_middles(const RgbdFrame& frame, const Table& table,
                         std::vector<FoundSegment>& segments, const SegmenterOptions& options,
                         double tolerance = 0.012, double least_shared_span = 0.8,
                         double occluder_gap = 0.04, double step = 0.01, double free_share = 0.3);

}  // namespace scenekb::perception::detail
