// The table: the dominant plane of the frame (RANSAC on a downsampled cloud), its inliers
// in the full cloud, and the table frame it defines. Internal to perception/.
#pragma once

#include <optional>
#include <vector>

#include "pcl_cloud.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

std::optional<Table> find_table(const Cloud& cloud, const RgbdFrame& frame,
                                const SegmenterOptions& options);

/// Height above the table (camera-frame point).
inline double height_above(const Table& table, const Eigen::Vector3f& p) {
  return table.plane.head<3>().dot(p.cast<double>()) + table.plane[3];
}

/// The points above the table, between the options' heights, whose projection lies inside
/// the outline (convex hull) of the table's inliers.
std::vector<int> points_above(const RgbdFrame& frame, const Table& table,
                              const SegmenterOptions& options);

}  // namespace scenekb::perception::detail
