#include "clusters.h"

#include <algorithm>
#include <map>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/comparator.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

namespace scenekb::perception::detail {

namespace {

// Neighbouring pixels join when both are candidates and their points are close. (PCL's
// EuclideanClusterComparator would do, but in PCL 1.13 its "exclude" labels are the ones it
// keeps.)
class CloseCandidates : public pcl::Comparator<Point> {
 public:
  CloseCandidates(std::vector<char> candidate, float tolerance)
      : candidate_(std::move(candidate)), squared_tolerance_(tolerance * tolerance) {}
  bool compare(int a, int b) const override {
    return candidate_[a] != 0 && candidate_[b] != 0 &&
           ((*input_)[a].getVector3fMap() - (*input_)[b].getVector3fMap()).squaredNorm() <
               squared_tolerance_;
  }

 private:
  std::vector<char> candidate_;
  float squared_tolerance_;
};

std::vector<std::vector<int>> organized_clusters(const Cloud::Ptr& cloud,
                                                 const std::vector<int>& indices,
                                                 const SegmenterOptions& options) {
  std::vector<char> candidate(cloud->size(), 0);
  for (int i : indices) candidate[i] = 1;
  auto comparator = std::make_shared<CloseCandidates>(
      std::move(candidate), static_cast<float>(options.cluster_tolerance));
  comparator->setInputCloud(cloud);
  pcl::OrganizedConnectedComponentSegmentation<Point, pcl::Label> components(comparator);
  components.setInputCloud(cloud);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> found;
  components.segment(labels, found);
  std::vector<std::vector<int>> clusters;
  for (const pcl::PointIndices& c : found) {
    const auto n = static_cast<int>(c.indices.size());
    // A component of one pixel that is no candidate (the background) is not a cluster.
    if (n < options.min_points || n > options.max_points) continue;
    clusters.emplace_back(c.indices.begin(), c.indices.end());
    std::sort(clusters.back().begin(), clusters.back().end());
  }
  std::sort(clusters.begin(), clusters.end(),
            [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace

std::vector<std::vector<int>> euclidean_clusters(const Cloud::Ptr& cloud,
                                                 const std::vector<int>& indices,
                                                 const SegmenterOptions& options) {
  if (indices.empty()) return {};
  if (cloud->isOrganized()) return organized_clusters(cloud, indices, options);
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

std::vector<std::vector<int>> convex_parts(const Cloud& cloud, const std::vector<int>& cluster,
                                           const SegmenterOptions& options) {
  auto points = std::make_shared<Cloud>();
  points->reserve(cluster.size());
  for (int i : cluster) points->push_back(cloud[i]);

  pcl::SupervoxelClustering<Point> supervoxels(static_cast<float>(options.voxel_resolution),
                                               static_cast<float>(options.seed_resolution));
  supervoxels.setUseSingleCameraTransform(false);
  supervoxels.setInputCloud(points);
  supervoxels.setColorImportance(0.0F);
  supervoxels.setSpatialImportance(1.0F);
  supervoxels.setNormalImportance(4.0F);
  std::map<std::uint32_t, pcl::Supervoxel<Point>::Ptr> voxels;
  supervoxels.extract(voxels);
  if (voxels.size() < 2) return {cluster};
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  supervoxels.getSupervoxelAdjacency(adjacency);

  pcl::LCCPSegmentation<Point> lccp;
  lccp.setConcavityToleranceThreshold(static_cast<float>(options.concavity_tolerance_deg));
  lccp.setSanityCheck(true);
  lccp.setSmoothnessCheck(true, static_cast<float>(options.voxel_resolution),
                          static_cast<float>(options.seed_resolution), 0.1F);
  lccp.setKFactor(0);
  const auto min_voxels = static_cast<std::uint32_t>(
      std::max(1.0, options.min_segment_share * static_cast<double>(voxels.size())));
  lccp.setMinSegmentSize(min_voxels);
  lccp.setInputSupervoxels(voxels, adjacency);
  lccp.segment();

  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = supervoxels.getLabeledCloud();
  lccp.relabelCloud(*labelled);

  // Points that no supervoxel took (label 0) go with their nearest labelled neighbour.
  std::vector<int> labelled_positions;
  for (std::size_t i = 0; i < labelled->size(); ++i)
    if ((*labelled)[i].label != 0) labelled_positions.push_back(static_cast<int>(i));
  if (labelled_positions.empty()) return {cluster};
  pcl::KdTreeFLANN<pcl::PointXYZL> nearest;
  nearest.setInputCloud(labelled, std::make_shared<pcl::Indices>(labelled_positions.begin(),
                                                                 labelled_positions.end()));
  std::map<std::uint32_t, std::vector<int>> parts;
  pcl::Indices found(1);
  std::vector<float> distances(1);
  for (std::size_t i = 0; i < labelled->size(); ++i) {
    std::uint32_t label = (*labelled)[i].label;
    if (label == 0 && nearest.nearestKSearch((*labelled)[i], 1, found, distances) == 1)
      label = (*labelled)[found[0]].label;
    parts[label].push_back(cluster[i]);
  }
  std::vector<std::vector<int>> out;
  out.reserve(parts.size());
  for (auto& [label, part] : parts) out.push_back(std::move(part));
  return out;
}

}  // namespace scenekb::perception::detail
