// Amodal completion of segments' boxes downwards: a segment whose lowest seen point is above
// the table (the top face of a block behind another, seen over it) has a box that floats.
// Where the camera cannot see below it, the object goes on down, to the first surface that
// is seen under it (a block it rests on) or to the table. Internal to perception/.
#pragma once

#include <vector>

#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

/// Lowers each floating box of `segments` (all of one frame) over the space hidden below
/// it, unless another segment stands under it (its footprint under this one's centre, its
/// top at or below this bottom): that is what it rests on. Below the box, in steps of
/// `step` metres, the segment's footprint is sampled and each sample looked up in the image: hidden
/// (something nearer is seen there: another object, or the segment itself), on a surface (seen
/// where the sample is, on another segment or the table), or free (seen through: something
/// farther). The box goes down while most samples are hidden, and stops above the first level where
/// a share `stop_share` of them is on a surface or free. A frame without intrinsics or not
/// organized is left as it is.
void complete_hidden_bottoms(const RgbdFrame& frame, const Table& table,
                             std::vector<FoundSegment>& segments, double step = 0.004,
                             double surface_tolerance = 0.012, double stop_share = 0.3);

}  // namespace scenekb::perception::detail
