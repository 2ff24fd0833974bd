#include "scenekb/perception/segmentation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "clusters.h"
#include "hidden_bottoms.h"
#include "hidden_middles.h"
#include "pcl_cloud.h"
#include "segment_box.h"
#include "segment_objects.h"
#include "settle_hues.h"
#include "table_plane.h"

namespace scenekb::perception {

engine::OptionProblems SegmenterOptions::validate() const {
  engine::OptionProblems p;
  const auto require = [&](bool ok, const char* field, const char* message) {
    if (!ok) p.push_back({field, message});
  };
  require(voxel_size > 0, "voxel_size", "must be positive");
  require(plane_threshold > 0, "plane_threshold", "must be positive");
  require(ransac_iterations > 0, "ransac_iterations", "must be positive");
  require(min_height >= 0, "min_height", "must not be negative");
  require(max_height > min_height, "max_height", "must be above min_height");
  require(cluster_tolerance > 0, "cluster_tolerance", "must be positive");
  require(min_points > 0, "min_points", "must be positive");
  require(max_points >= min_points, "max_points", "must be at least min_points");
  require(voxel_resolution > 0, "voxel_resolution", "must be positive");
  require(seed_resolution > voxel_resolution, "seed_resolution", "must be above voxel_resolution");
  require(concavity_tolerance_deg >= 0, "concavity_tolerance_deg", "must not be negative");
  require(min_segment_share >= 0 && min_segment_share < 1, "min_segment_share",
          "must be in [0, 1)");
  require(color_split_hue_deg >= 0 && color_split_hue_deg <= 180, "color_split_hue_deg",
          "must be in [0, 180]");
  require(color_split_min_saturation >= 0 && color_split_min_saturation <= 1,
          "color_split_min_saturation", "must be in [0, 1]");
  require(supervoxel_color_importance >= 0 && std::isfinite(supervoxel_color_importance),
          "supervoxel_color_importance", "must be finite and not negative");
  require(height_quantile >= 0 && height_quantile < 0.5, "height_quantile", "must be in [0, 0.5)");
  return p;
}

namespace detail {

void check(const SegmenterOptions& o) {
  engine::require_valid_options("SegmenterOptions", o.validate());
}

std::vector<FoundSegment> segment_objects(const Cloud::Ptr& cloud, const RgbdFrame& frame,
                                          const Table& table, const SegmenterOptions& options) {
  const std::vector<int> above = points_above(frame, table, options);
  std::vector<std::vector<int>> parts;
  for (std::vector<int>& cluster : euclidean_clusters(cloud, above, options)) {
    if (options.clustering == Clustering::kEuclidean) {
      parts.push_back(std::move(cluster));
      continue;
    }
    std::vector<std::vector<int>> cluster_parts = convex_parts(*cloud, cluster, options);
    settle_hues(frame, cluster_parts, options);
    for (std::vector<int>& part : cluster_parts)
      if (static_cast<int>(part.size()) >= options.min_points) parts.push_back(std::move(part));
  }
  std::vector<FoundSegment> segments;
  segments.reserve(parts.size());
  for (std::vector<int>& part : parts)
    segments.push_back(describe_segment(frame, table, std::move(part), options));
  // Pieces are joined before the bottoms are completed (an object lying across a hidden
  // middle would otherwise be completed down through it, to the table) and again after (the
  // far end of a box under an object may show its top alone, floating until completed); a
  // joined segment is described again from its points, and completed again.
  if (options.join_hidden_middles) join_hidden_middles(frame, table, segments, options);
  if (options.complete_hidden_bottoms) complete_hidden_bottoms(frame, table, segments);
  if (options.join_hidden_middles && join_hidden_middles(frame, table, segments, options) &&
      options.complete_hidden_bottoms)
    complete_hidden_bottoms(frame, table, segments);
  // Reported left to right in the image, so that ids read like the picture: by the image
  // column of the centroid, x / z (camera x alone orders near and far ones wrongly). A
  // cloud in some other frame may put a centroid at z <= 0: x then, so that the order is
  // still a total one.
  // Columns are compared in bands of 0.02 (about a degree of the image): segments one above
  // the other (a stack seen from the front) fall in one band and go top first, so that the
  // last bits of a centroid do not swap their ids.
  auto place = [](const FoundSegment& s) {
    const Eigen::Vector3d& c = s.camera_centroid;
    const double z = c.z() > 1e-9 ? c.z() : 1.0;
    return std::pair(std::floor(c.x() / z / 0.02), c.y() / z);
  };
  std::sort(segments.begin(), segments.end(),
            [&](const FoundSegment& a, const FoundSegment& b) { return place(a) < place(b); });
  for (std::size_t k = 0; k < segments.size(); ++k) segments[k].id = static_cast<int>(k) + 1;
  return segments;
}

}  // namespace detail

namespace {

// The frame as PCL's cloud, once the options and the frame are found sound.
detail::Cloud::Ptr checked_cloud(const RgbdFrame& frame, const SegmenterOptions& options,
                                 const char* caller) {
  detail::check(options);
  require_valid(frame, caller);
  return detail::to_pcl(frame);
}

}  // namespace

std::optional<Table> fit_table(const RgbdFrame& frame, const SegmenterOptions& options) {
  return detail::find_table(*checked_cloud(frame, options, "fit_table"), frame, options);
}

Segmentation segment_tabletop(const RgbdFrame& frame, const SegmenterOptions& options) {
  Segmentation out;
  const detail::Cloud::Ptr cloud = checked_cloud(frame, options, "segment_tabletop");
  out.table = detail::find_table(*cloud, frame, options);
  if (out.table) out.segments = detail::segment_objects(cloud, frame, *out.table, options);
  return out;
}

}  // namespace scenekb::perception
