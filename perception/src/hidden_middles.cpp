#include "hidden_middles.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "scenekb/kb/geometry.h"
#include "segment_box.h"
#include "visibility.h"

namespace scenekb::perception::detail {

namespace {

constexpr std::size_t kLeastSamples = 10;  // seen, of a gap: fewer tell nothing

kb::OrientedBox box_of(const kb::Segment& s) { return {s.centroid, s.orientation, s.extents}; }

// A box's extent along the two horizontal axes of a frame (`frame_from_table`, rotation
// about z with its origin): min and max of its corners.
struct Span2 {
  Eigen::Vector2d low{1e300, 1e300}, high{-1e300, -1e300};
};
Span2 span_in(const Eigen::Isometry3d& frame_from_table, const kb::Segment& s) {
  Span2 out;
  const Eigen::Matrix3d r = s.orientation.normalized().toRotationMatrix();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d sign((corner & 1) != 0 ? 1 : -1, (corner & 2) != 0 ? 1 : -1,
                               (corner & 4) != 0 ? 1 : -1);
    const Eigen::Vector3d p =
        frame_from_table * (s.centroid + r * (sign.cwiseProduct(s.extents) / 2));
    out.low = out.low.cwiseMin(p.head<2>());
    out.high = out.high.cwiseMax(p.head<2>());
  }
  return out;
}

// The gap between two pieces, as a box in the table frame, when they are two ends of one
// box (the geometric tests of join_hidden_middles), else nothing.
std::optional<kb::OrientedBox> gap_between(const kb::Segment& a, const kb::Segment& b,
                                           double tolerance, double least_shared_span) {
  const kb::OrientedBox ba = box_of(a), bb = box_of(b);
  const double bottom = std::max(kb::bottom_z(ba), kb::bottom_z(bb));
  const double top = std::min(kb::top_z(ba), kb::top_z(bb));
  if (std::abs(kb::bottom_z(ba) - kb::bottom_z(bb)) > tolerance ||
      std::abs(kb::top_z(ba) - kb::top_z(bb)) > tolerance || top <= bottom)
    return std::nullopt;
  // The first piece's frame, turned about z only.
  const Eigen::Matrix3d ra = a.orientation.normalized().toRotationMatrix();
  const double yaw = std::atan2(ra(1, 0), ra(0, 0));
  Eigen::Isometry3d table_from_frame = Eigen::Isometry3d::Identity();
  table_from_frame.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  table_from_frame.translation() = a.centroid;
  const Eigen::Isometry3d frame_from_table = table_from_frame.inverse();
  const Span2 sa = span_in(frame_from_table, a), sb = span_in(frame_from_table, b);
  const Eigen::Vector2d to_b = (frame_from_table * b.centroid).head<2>();
  const int along = std::abs(to_b.x()) >= std::abs(to_b.y()) ? 0 : 1, across = 1 - along;
  const double shared =
      std::min(sa.high[across], sb.high[across]) - std::max(sa.low[across], sb.low[across]);
  const double joint =
      std::max(sa.high[across], sb.high[across]) - std::min(sa.low[across], sb.low[across]);
  if (joint <= 0 || shared < least_shared_span * joint) return std::nullopt;
  const bool forward = to_b[along] > 0;
  const double from = forward ? sa.high[along] : sb.high[along];
  const double to = forward ? sb.low[along] : sa.low[along];
  if (to - from < 2 * tolerance) return std::nullopt;
  Eigen::Vector3d centre_in_frame = Eigen::Vector3d::Zero(), extents = Eigen::Vector3d::Zero();
  centre_in_frame[along] = (from + to) / 2;
  extents[along] = to - from;
  centre_in_frame[across] =
      (std::max(sa.low[across], sb.low[across]) + std::min(sa.high[across], sb.high[across])) / 2;
  extents[across] = shared;
  centre_in_frame.z() = 0;
  kb::OrientedBox gap;
  gap.centre = table_from_frame * centre_in_frame;
  gap.centre.z() = (bottom + top) / 2;
  gap.orientation = Eigen::Quaterniond(table_from_frame.linear());
  gap.extents = Eigen::Vector3d(extents.x(), extents.y(), top - bottom);
  return gap;
}

// Whether the other segments let the gap be a hidden middle: one lies over part of it (the
// rest may be in its shadow), none stands in it.
bool covered_not_filled(const std::vector<FoundSegment>& segments, std::size_t a, std::size_t b,
                        const kb::OrientedBox& gap, double tolerance, double occluder_gap) {
  const double top = kb::top_z(gap);
  bool covered = false;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    if (k == a || k == b) continue;
    const kb::OrientedBox c = box_of(segments[k].segment);
    const double bottom = kb::bottom_z(c);
    if (kb::footprint_overlap(c, gap) <= 0) continue;
    // At the pieces' level (a block between them, perhaps seen by its top alone, its box
    // floating until its bottom is completed), or reaching down into the gap: it stands in
    // the gap.
    if (kb::top_z(c) <= top + tolerance || bottom < top - tolerance) return false;
    if (bottom <= top + occluder_gap) covered = true;
  }
  return covered;
}

// Whether the camera does not see the gap empty.
bool unseen(const RgbdFrame& frame, const Table& table, const std::vector<int>& owners,
            const kb::OrientedBox& gap, double tolerance, double step, double free_share) {
  const Eigen::Isometry3d camera_from_table = table.table_from_camera.inverse();
  const Eigen::Matrix3d r = gap.orientation.normalized().toRotationMatrix();
  const auto count = [&](double extent) {
    return std::max(1, static_cast<int>(std::ceil(extent / step)));
  };
  const int nx = count(gap.extents.x()), ny = count(gap.extents.y()), nz = count(gap.extents.z());
  std::size_t seen = 0, free = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Eigen::Vector3d local((i + 0.5) / nx - 0.5, (j + 0.5) / ny - 0.5,
                                    (k + 0.5) / nz - 0.5);
        const Look look = look_at(frame, camera_from_table, owners,
                                  gap.centre + r * local.cwiseProduct(gap.extents), tolerance);
        if (look.sight == Sight::kUnknown) continue;
        ++seen;
        if (look.sight == Sight::kThrough || (look.sight == Sight::kSurface && look.owner == -1))
          ++free;
      }
  return seen >= kLeastSamples &&
         static_cast<double>(free) < free_share * static_cast<double>(seen);
}

}  // namespace

bool join_hidden_middles(const RgbdFrame& frame, const Table& table,
                         std::vector<FoundSegment>& segments, const SegmenterOptions& options,
                         double tolerance, double least_shared_span, double occluder_gap,
                         double step, double free_share) {
  if (!frame.organized() || !frame.intrinsics) return false;
  bool any = false;
  for (bool joined = true; joined;) {
    joined = false;
    const std::vector<int> owners = pixel_owners(frame, table, segments);
    for (std::size_t a = 0; a < segments.size() && !joined; ++a)
      for (std::size_t b = a + 1; b < segments.size() && !joined; ++b) {
        const std::optional<kb::OrientedBox> gap =
            gap_between(segments[a].segment, segments[b].segment, tolerance, least_shared_span);
        if (!gap || !covered_not_filled(segments, a, b, *gap, tolerance, occluder_gap) ||
            !unseen(frame, table, owners, *gap, tolerance, step, free_share))
          continue;
        std::vector<int> points = std::move(segments[a].indices);
        points.insert(points.end(), segments[b].indices.begin(), segments[b].indices.end());
        std::sort(points.begin(), points.end());
        segments[a] = describe_segment(frame, table, std::move(points), options);
        segments.erase(segments.begin() + static_cast<std::ptrdiff_t>(b));
        joined = any = true;
      }
  }
  return any;
}

}  // namespace scenekb::perception::detail
