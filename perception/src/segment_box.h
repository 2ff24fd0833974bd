// A segment's observation: the oriented box of its points in the table frame (the smallest
// rectangle around their footprint, between two quantiles of their heights, down to the
// plane if it rests on it: SegmenterOptions), and its mean colour. Internal to perception/.
#pragma once

#include <vector>

#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

FoundSegment describe_segment(const RgbdFrame& frame, const Table& table, std::vector<int> indices,
                              const SegmenterOptions& options);

}  // namespace scenekb::perception::detail
