#include "scenekb/perception/segmentation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "clusters.h"
#include "pcl_cloud.h"
#include "segment_box.h"
#include "table_plane.h"

namespace scenekb::perception {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("SegmenterOptions: ") + what);
}

void check(const SegmenterOptions& o) {
  require(o.voxel_size > 0, "voxel_size must be positive");
  require(o.plane_threshold > 0, "plane_threshold must be positive");
  require(o.ransac_iterations > 0, "ransac_iterations must be positive");
  require(o.min_height >= 0 && o.max_height > o.min_height, "need 0 <= min_height < max_height");
  require(o.cluster_tolerance > 0, "cluster_tolerance must be positive");
  require(o.min_points > 0 && o.max_points >= o.min_points, "need 0 < min_points <= max_points");
  require(o.voxel_resolution > 0 && o.seed_resolution > o.voxel_resolution,
          "need 0 < voxel_resolution < seed_resolution");
  require(o.concavity_tolerance_deg >= 0, "concavity_tolerance_deg must not be negative");
  require(o.min_segment_share >= 0 && o.min_segment_share < 1,
          "min_segment_share must be in [0, 1)");
  require(o.colour_split_hue_deg >= 0 && o.colour_split_hue_deg <= 180,
          "colour_split_hue_deg must be in [0, 180]");
  require(o.colour_split_min_saturation >= 0 && o.colour_split_min_saturation <= 1,
          "colour_split_min_saturation must be in [0, 1]");
  require(o.supervoxel_colour_importance >= 0 && std::isfinite(o.supervoxel_colour_importance),
          "supervoxel_colour_importance must be finite and not negative");
  require(o.height_quantile >= 0 && o.height_quantile < 0.5, "height_quantile must be in [0, 0.5)");
}

// The frame as PCL's cloud, once the options and the frame are found sound.
detail::Cloud::Ptr checked_cloud(const RgbdFrame& frame, const SegmenterOptions& options,
                                 const char* caller) {
  check(options);
  if (frame.colors.size() != frame.points.size())
    throw std::invalid_argument(std::string(caller) + ": " + std::to_string(frame.points.size()) +
                                " points but " + std::to_string(frame.colors.size()) + " colours");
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
  if (!out.table) return out;

  const std::vector<int> above = detail::points_above(frame, *out.table, options);
  std::vector<std::vector<int>> parts;
  for (std::vector<int>& cluster : detail::euclidean_clusters(cloud, above, options)) {
    if (options.clustering == Clustering::euclidean) {
      parts.push_back(std::move(cluster));
      continue;
    }
    for (std::vector<int>& part : detail::convex_parts(*cloud, cluster, options))
      if (static_cast<int>(part.size()) >= options.min_points) parts.push_back(std::move(part));
  }
  for (std::vector<int>& part : parts)
    out.segments.push_back(detail::describe_segment(frame, *out.table, std::move(part), options));
  // Reported left to right in the image, so that ids read like the picture: by the image
  // column of the centroid, x / z (camera x alone orders near and far ones wrongly). A
  // cloud in some other frame may put a centroid at z <= 0: x then, so that the order is
  // still a total one.
  auto column = [](const FoundSegment& s) {
    const Eigen::Vector3d& c = s.camera_centroid;
    return c.z() > 1e-9 ? c.x() / c.z() : c.x();
  };
  std::sort(out.segments.begin(), out.segments.end(),
            [&](const FoundSegment& a, const FoundSegment& b) { return column(a) < column(b); });
  for (std::size_t k = 0; k < out.segments.size(); ++k)
    out.segments[k].id = static_cast<int>(k) + 1;
  return out;
}

}  // namespace scenekb::perception
