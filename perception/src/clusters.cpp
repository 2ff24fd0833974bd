#include "clusters.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>
#include <boost/pending/disjoint_sets.hpp>

#include "convex_grouping.h"
#include "hue.h"
#include "tiling_consensus.h"

namespace scenekb::perception::detail {

namespace {

// Clusters over the pixel grid: a candidate joins its left and upper neighbours when they
// are candidates and their points are closer than the tolerance (4-connectivity, as PCL's
// OrganizedConnectedComponentSegmentation). Boost's disjoint sets over the candidates
// (distinct indices), with no comparator called per pair of pixels: only the frame-sized
// tables touch the background.
std::vector<std::vector<int>> organized_clusters(const Cloud& cloud,
                                                 const std::vector<int>& indices,
                                                 const SegmenterOptions& options) {
  const auto width = static_cast<std::size_t>(cloud.width);
  std::vector<char> candidate(cloud.size(), 0);
  for (int i : indices) candidate[static_cast<std::size_t>(i)] = 1;
  boost::disjoint_sets_with_storage<> components(cloud.size());
  const auto squared_tolerance =
      static_cast<float>(options.cluster_tolerance * options.cluster_tolerance);
  auto join_if_close = [&](std::size_t a, std::size_t b) {
    // Written so that a NaN distance does not join.
    if (candidate[b] != 0 &&
        (cloud[a].getVector3fMap() - cloud[b].getVector3fMap()).squaredNorm() < squared_tolerance)
      components.union_set(a, b);
  };
  for (int i : indices) {
    const auto at = static_cast<std::size_t>(i);
    if (at % width != 0) join_if_close(at, at - 1);
    if (at >= width) join_if_close(at, at - width);
  }
  std::vector<int> sorted = indices;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> cluster_of_root(cloud.size(), -1);
  std::vector<std::vector<int>> found;
  for (int i : sorted) {
    int& cluster = cluster_of_root[components.find_set(static_cast<std::size_t>(i))];
    if (cluster < 0) {
      cluster = static_cast<int>(found.size());
      found.emplace_back();
    }
    found[static_cast<std::size_t>(cluster)].push_back(i);  // in increasing order
  }
  std::vector<std::vector<int>> clusters;
  for (std::vector<int>& c : found) {
    const auto n = static_cast<long>(c.size());
    if (n >= options.min_points && n <= options.max_points) clusters.push_back(std::move(c));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

// Whether two supervoxels' mean colours are of clearly different hues: both saturated and
// bright enough to have a hue, and that far apart on the colour wheel. Shading changes a
// face's value, not its hue, so faces of one block in different light stay together.
bool hues_differ(const pcl::PointXYZRGBA& a, const pcl::PointXYZRGBA& b,
                 const SegmenterOptions& options) {
  const Hsv x = hsv_of(a.r, a.g, a.b), y = hsv_of(b.r, b.g, b.b);
  if (x.saturation < options.color_split_min_saturation ||
      y.saturation < options.color_split_min_saturation || x.value < kLeastHuedValue ||
      y.value < kLeastHuedValue)
    return false;
  return hue_distance(x.hue, y.hue) > options.color_split_hue_deg;
}

using SupervoxelMap = std::map<std::uint32_t, pcl::Supervoxel<Point>::Ptr>;

// LCCP's convexity test of the supervoxel graph's edges, with edges of strong hue contrast
// cut too. The cut clears the edge's `is_valid` after LCCP has set it from convexity, so
// that the grouping's last step still merges a part too small to stand alone (a strip of
// printed colour, say) into its largest neighbour, across a colour edge too. The grouping
// itself is ours (group_convex: LCCP's, in an order of the graph's, not of addresses).
// `is_convex` is left alone: with a k-factor above 0 (we use 0) a cut edge would still
// count as convex support.
class ColorAwareLccp : public pcl::LCCPSegmentation<Point> {
 public:
  void classify_edges(const SegmenterOptions& options) {
    calculateConvexConnections(sv_adjacency_list_);
    if (options.color_split_hue_deg > 0)
      for (auto [edge, end] = boost::edges(sv_adjacency_list_); edge != end; ++edge) {
        const std::uint32_t a = sv_adjacency_list_[boost::source(*edge, sv_adjacency_list_)];
        const std::uint32_t b = sv_adjacency_list_[boost::target(*edge, sv_adjacency_list_)];
        if (hues_differ(sv_label_to_supervoxel_map_.at(a)->centroid_,
                        sv_label_to_supervoxel_map_.at(b)->centroid_, options))
          sv_adjacency_list_[*edge].is_valid = false;
      }
    applyKconvexity(k_factor_);
  }

  // The supervoxel graph's edges, with supervoxels numbered by `index` (label -> 0..n-1). An
  // edge parts when its surfaces are concave or its colours are cut, whether or not
  // another check (sanity, smoothness) already made it invalid.
  std::vector<Tiling::Edge> edges(const std::map<std::uint32_t, int>& index,
                                  const SegmenterOptions& options) const {
    std::vector<Tiling::Edge> out;
    for (auto [edge, end] = boost::edges(sv_adjacency_list_); edge != end; ++edge) {
      const std::uint32_t a = sv_adjacency_list_[boost::source(*edge, sv_adjacency_list_)];
      const std::uint32_t b = sv_adjacency_list_[boost::target(*edge, sv_adjacency_list_)];
      const auto& properties = sv_adjacency_list_[*edge];
      out.push_back({index.at(a), index.at(b), properties.is_valid,
                     concave(a, b, properties.normal_difference) ||
                         (options.color_split_hue_deg > 0 &&
                          hues_differ(sv_label_to_supervoxel_map_.at(a)->centroid_,
                                      sv_label_to_supervoxel_map_.at(b)->centroid_, options))});
    }
    return out;
  }

 private:
  // LCCP's convexity criterion alone, without its sanity and smoothness checks: the
  // surfaces bend towards each other's normals, by more than the tolerance.
  bool concave(std::uint32_t a, std::uint32_t b, float normal_angle_deg) const {
    const auto& from = *sv_label_to_supervoxel_map_.at(a);
    const auto& to = *sv_label_to_supervoxel_map_.at(b);
    const Eigen::Vector3f to_from = from.centroid_.getVector3fMap() - to.centroid_.getVector3fMap();
    const Eigen::Vector3f n_from = from.normal_.getNormalVector3fMap().normalized();
    const Eigen::Vector3f n_to = to.normal_.getNormalVector3fMap().normalized();
    return normal_angle_deg >= concavity_tolerance_threshold_ &&
           pcl::getAngle3D(to_from, n_from) > pcl::getAngle3D(to_from, n_to);
  }
};

}  // namespace

std::vector<std::vector<int>> euclidean_clusters(const Cloud::Ptr& cloud,
                                                 const std::vector<int>& indices,
                                                 const SegmenterOptions& options) {
  if (indices.empty()) return {};
  if (cloud->isOrganized()) return organized_clusters(*cloud, indices, options);
  auto index_set = std::make_shared<pcl::Indices>(indices.begin(), indices.end());
  auto tree = std::make_shared<pcl::search::KdTree<Point>>();
  tree->setInputCloud(cloud, index_set);
  pcl::EuclideanClusterExtraction<Point> extraction;
  extraction.setClusterTolerance(options.cluster_tolerance);
  extraction.setMinClusterSize(options.min_points);
  extraction.setMaxClusterSize(options.max_points);
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.setIndices(index_set);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<std::vector<int>> clusters;
  clusters.reserve(found.size());
  for (pcl::PointIndices& c : found) {
    clusters.emplace_back(c.indices.begin(), c.indices.end());
    std::sort(clusters.back().begin(), clusters.back().end());
  }
  return clusters;
}

namespace {

// The convex split of the supervoxels' input over their current tiling.
Tiling convex_split(pcl::SupervoxelClustering<Point>& supervoxels, const SupervoxelMap& voxels,
                    const SegmenterOptions& options) {
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  supervoxels.getSupervoxelAdjacency(adjacency);
  // Two blocks stacked flush have coplanar faces and no concave edge between them: a strong
  // change of hue cuts them apart where convexity cannot.
  ColorAwareLccp lccp;
  lccp.setConcavityToleranceThreshold(static_cast<float>(options.concavity_tolerance_deg));
  lccp.setSanityCheck(true);
  lccp.setSmoothnessCheck(true, static_cast<float>(options.voxel_resolution),
                          static_cast<float>(options.seed_resolution), 0.1F);
  lccp.setKFactor(0);
  lccp.setInputSupervoxels(voxels, adjacency);
  lccp.classify_edges(options);

  std::map<std::uint32_t, int> index;  // supervoxel label -> 0..n-1
  for (const auto& [label, voxel] : voxels) index.emplace(label, static_cast<int>(index.size()));
  Tiling t;
  t.edges = lccp.edges(index, options);
  const auto min_voxels = static_cast<std::size_t>(
      std::max(1.0, options.min_segment_share * static_cast<double>(voxels.size())));
  const std::vector<int> part_of = group_convex(voxels.size(), t.edges, min_voxels);
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = supervoxels.getLabeledCloud();
  t.supervoxel.reserve(labelled->size());
  t.part.reserve(labelled->size());
  for (const pcl::PointXYZL& p : *labelled) {
    const auto found = index.find(p.label);
    t.supervoxel.push_back(found == index.end() ? -1 : found->second);
    t.part.push_back(found == index.end() ? -1 : part_of[static_cast<std::size_t>(found->second)]);
  }
  return t;
}

}  // namespace

std::vector<std::vector<int>> convex_parts(const Cloud& cloud, const std::vector<int>& cluster,
                                           const SegmenterOptions& options) {
  auto points = std::make_shared<Cloud>();
  points->reserve(cluster.size());
  for (int i : cluster) points->push_back(cloud[i]);

  pcl::SupervoxelClustering<Point> supervoxels(static_cast<float>(options.voxel_resolution),
                                               static_cast<float>(options.seed_resolution));
  supervoxels.setUseSingleCameraTransform(false);
  supervoxels.setInputCloud(points);
  supervoxels.setColorImportance(static_cast<float>(options.supervoxel_color_importance));
  supervoxels.setSpatialImportance(1.0F);
  supervoxels.setNormalImportance(4.0F);
  SupervoxelMap voxels;
  supervoxels.extract(voxels);
  if (voxels.size() < 2) return {cluster};
  const Tiling first = convex_split(supervoxels, voxels, options);
  std::vector<int> part = first.part;
  if (options.second_tiling) {
    supervoxels.refineSupervoxels(1, voxels);
    if (voxels.size() >= 2) {
      const auto least =
          static_cast<std::size_t>(options.min_segment_share * static_cast<double>(cluster.size()));
      const Tiling second = convex_split(supervoxels, voxels, options);
      part = reconcile_tilings(first, second, least);
      // A point left to place (where the tilings disagree) goes where most of its
      // supervoxel went, in the refined tiling first.
      place_by_supervoxel(part, second.supervoxel);
      place_by_supervoxel(part, first.supervoxel);
    }
  }

  // Points of no supervoxel go with their nearest neighbour that has a part. The tree is
  // built only when some point needs it: its construction is dear.
  std::vector<int> placed;
  for (std::size_t i = 0; i < part.size(); ++i)
    if (part[i] >= 0) placed.push_back(static_cast<int>(i));
  if (placed.empty()) return {cluster};
  if (placed.size() < part.size()) {
    pcl::KdTreeFLANN<Point> nearest;
    nearest.setInputCloud(points, std::make_shared<pcl::Indices>(placed.begin(), placed.end()));
    pcl::Indices found(1);
    std::vector<float> distances(1);
    std::vector<int> placed_part = part;  // neighbours are looked up among the first placing
    for (std::size_t i = 0; i < part.size(); ++i)
      if (part[i] < 0 && nearest.nearestKSearch((*points)[i], 1, found, distances) == 1)
        placed_part[i] = part[static_cast<std::size_t>(found[0])];
    part = std::move(placed_part);
  }
  std::map<int, std::vector<int>> parts;
  for (std::size_t i = 0; i < part.size(); ++i) parts[part[i]].push_back(cluster[i]);
  std::vector<std::vector<int>> out;
  out.reserve(parts.size());
  for (auto& [label, members] : parts) out.push_back(std::move(members));
  return out;
}

}  // namespace scenekb::perception::detail
