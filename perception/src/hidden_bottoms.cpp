#include "hidden_bottoms.h"

#include <algorithm>
#include <cmath>

#include "scenekb/kb/geometry.h"
#include "visibility.h"

namespace scenekb::perception::detail {

namespace {

constexpr std::size_t kMaxSamples = 400;  // of a footprint: enough to take shares of

kb::OrientedBox box_of(const kb::Segment& s) { return {s.centroid, s.orientation, s.extents}; }

// Whether another segment stands under this one: its top at or below this one's bottom,
// its footprint under this one's centre (where the weight of a block resting on it must
// be). A neighbour's box, whose noise reaches a little way under the next block, is not.
bool rests_on_another(const std::vector<FoundSegment>& segments, std::size_t k, double tolerance) {
  const kb::Segment& self = segments[k].segment;
  const double bottom = kb::bottom_z(box_of(self));
  for (std::size_t j = 0; j < segments.size(); ++j) {
    if (j == k) continue;
    const kb::Segment& other = segments[j].segment;
    if (kb::top_z(box_of(other)) > bottom + tolerance) continue;
    const Eigen::Vector3d local =
        other.orientation.normalized().conjugate() * (self.centroid - other.centroid);
    if (std::abs(local.x()) <= other.extents.x() / 2 &&
        std::abs(local.y()) <= other.extents.y() / 2)
      return true;
  }
  return false;
}

}  // namespace

void complete_hidden_bottoms(const RgbdFrame& frame, const Table& table,
                             std::vector<FoundSegment>& segments, double step,
                             double surface_tolerance, double stop_share) {
  if (!frame.organized() || !frame.intrinsics || segments.empty()) return;
  const std::vector<int> owner = pixel_owners(frame, table, segments);
  const Eigen::Isometry3d camera_from_table = table.table_from_camera.inverse();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    kb::Segment& s = segments[k].segment;
    const double bottom = s.centroid.z() - s.extents.z() / 2;
    const double top = s.centroid.z() + s.extents.z() / 2;
    if (bottom < step) continue;  // on the table already
    if (rests_on_another(segments, k, surface_tolerance)) continue;
    // The footprint as the segment's own points show it, evenly thinned.
    const std::vector<int>& indices = segments[k].indices;
    const std::size_t stride = std::max<std::size_t>(1, indices.size() / kMaxSamples);
    std::vector<Eigen::Vector2d> footprint;
    for (std::size_t n = 0; n < indices.size(); n += stride) {
      const Eigen::Vector3d q = table.table_from_camera * frame.points[indices[n]].cast<double>();
      if (q.allFinite()) footprint.emplace_back(q.x(), q.y());
    }
    if (footprint.empty()) continue;
    double low = bottom;
    const int levels = static_cast<int>(std::floor(bottom / step + 0.5));
    for (int level = 1; level <= levels; ++level) {
      const double h = std::max(bottom - level * step, 0.0);
      std::size_t hidden = 0, stops = 0;
      for (const Eigen::Vector2d& xy : footprint) {
        // Seen through (free space), or a surface of another object or the table where the
        // sample is: the object ends above. Else the sample is behind something nearer
        // (itself included).
        const Look look =
            look_at(frame, camera_from_table, owner, {xy.x(), xy.y(), h}, surface_tolerance);
        if (look.sight == Sight::kUnknown) continue;
        const bool on_another =
            look.sight == Sight::kSurface && look.owner != static_cast<int>(k) + 1;
        ++(look.sight == Sight::kThrough || on_another ? stops : hidden);
      }
      const double counted = static_cast<double>(hidden + stops);
      if (counted == 0 || static_cast<double>(stops) >= stop_share * counted) break;
      low = h;
    }
    if (low >= bottom) continue;
    s.centroid.z() = (low + top) / 2;
    s.extents.z() = top - low;
  }
}

}  // namespace scenekb::perception::detail
