// Points given back to the segment of their own colour. Convex parts are grown from
// supervoxels, and a supervoxel on the edge between two touching blocks of different hues
// goes whole to one of them: the box of that block then takes in a sliver of its
// neighbour (a centimetre too long, its centre off), and the neighbour's shrinks.
#pragma once

#include <vector>

#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

/// Among `parts` (indices into the frame's points, each a segment), every point with a hue
/// (saturation and value at least color_split_min_saturation and 0.15) that is more than
/// color_split_hue_deg from its part's mean hue, and within it of another part's that
/// comes within cluster_tolerance of it, moves to that part (the nearest in hue). A part's
/// hue is the circular mean of its hued points', taken before any point moves; a part
/// with hued points for fewer than half of its points has none, and neither gives nor takes
/// points (a white block keeps a red sliver). "Comes within" is measured to the part's
/// bounding box in the camera frame, a few centimetres wider than a tilted block: the hue
/// decides, the reach only keeps points from jumping to a far part of the cluster. Nothing
/// moves when color_split_hue_deg is 0 (hue not used).
void settle_hues(const RgbdFrame& frame, std::vector<std::vector<int>>& parts,
                 const SegmenterOptions& options);

}  // namespace scenekb::perception::detail
