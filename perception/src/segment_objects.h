// The steps of segment_tabletop() after the table is found, for callers that have the cloud
// and the table already (the runner fits the table once a frame, for the world frame and for
// every source). Internal to perception/.
#pragma once

#include <vector>

#include "pcl_cloud.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

/// @throws std::invalid_argument for options out of range, named in the message.
void check(const SegmenterOptions& options);

/// The objects on `table`: clusters of the points above it (split at concave edges as
/// `options.clustering` says), as segments ordered left to right in the image, ids 1, 2, ...
/// `cloud` is `frame` as PCL's cloud; `options` must have passed check().
std::vector<FoundSegment> segment_objects(const Cloud::Ptr& cloud, const RgbdFrame& frame,
                                          const Table& table, const SegmenterOptions& options);

}  // namespace scenekb::perception::detail
