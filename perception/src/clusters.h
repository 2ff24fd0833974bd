// Grouping the points above the table into objects: Euclidean clusters, and the split of a
// cluster at its concave edges (supervoxels + LCCP). Internal to perception/.
#pragma once

#include <vector>

#include "pcl_cloud.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

/// Clusters of `indices` (into `cloud`): sets of points joined by steps shorter than the
/// cluster tolerance, each a sorted list of indices into `cloud`, those of fewer than
/// min_points (or more than max_points) left out. An organized cloud is clustered over its
/// pixel grid (neighbouring pixels, linear in the image); an unorganized one with a k-d tree.
std::vector<std::vector<int>> euclidean_clusters(const Cloud::Ptr& cloud,
                                                 const std::vector<int>& indices,
                                                 const SegmenterOptions& options);

/// The parts of one cluster that meet at concave edges. Every point of the cluster is in
/// exactly one part; a cluster that does not split comes back whole.
std::vector<std::vector<int>> convex_parts(const Cloud& cloud, const std::vector<int>& cluster,
                                           const SegmenterOptions& options);

}  // namespace scenekb::perception::detail
