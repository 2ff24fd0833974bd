#include "visibility.h"

#include <cmath>

namespace scenekb::perception::detail {

std::vector<int> pixel_owners(const RgbdFrame& frame, const Table& table,
                              const std::vector<FoundSegment>& segments) {
  std::vector<int> owner(frame.points.size(), 0);
  for (int i : table.inliers)
    if (i >= 0 && static_cast<std::size_t>(i) < owner.size()) owner[i] = -1;
  for (std::size_t k = 0; k < segments.size(); ++k)
    for (int i : segments[k].indices)
      if (i >= 0 && static_cast<std::size_t>(i) < owner.size()) owner[i] = static_cast<int>(k) + 1;
  return owner;
}

Look look_at(const RgbdFrame& frame, const Eigen::Isometry3d& camera_from_table,
             const std::vector<int>& owners, const Eigen::Vector3d& point, double tolerance) {
  if (!frame.organized() || !frame.intrinsics) return {};
  const Eigen::Vector3d sample = camera_from_table * point;
  const std::optional<Eigen::Vector2d> pixel = frame.intrinsics->project(sample);
  if (!pixel) return {};
  const long u = std::lround(pixel->x()), v = std::lround(pixel->y());
  if (u < 0 || v < 0 || u >= frame.width || v >= frame.height) return {};
  const std::size_t i = static_cast<std::size_t>(v) * frame.width + static_cast<std::size_t>(u);
  const Eigen::Vector3f& seen = frame.points[i];
  if (!seen.allFinite() || i >= owners.size()) return {};
  const double seen_depth = seen.z(), depth = sample.z();
  if (seen_depth > depth + tolerance) return {Sight::kThrough, owners[i]};
  if (seen_depth >= depth - tolerance) return {Sight::kSurface, owners[i]};
  return {Sight::kHidden, owners[i]};
}

}  // namespace scenekb::perception::detail
