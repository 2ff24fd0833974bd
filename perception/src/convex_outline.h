// Point-in-convex-polygon tests in O(log n). Internal to perception/; plain Eigen.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace scenekb::perception::detail {

/// The convex hull of some vertices (a hull's, in any order, collinear and repeated ones
/// allowed) and which points lie in it, its border included. The hull is a fan of
/// triangles from its first vertex, and a binary search finds the one that could hold a
/// point: a point costs O(log n), where walking every edge (cv::pointPolygonTest) costs
/// O(n). A hull of collinear vertices holds the points of the segment between its ends.
class ConvexOutline {
 public:
  explicit ConvexOutline(std::vector<Eigen::Vector2d> vertices);

  bool contains(const Eigen::Vector2d& p) const;

 private:
  std::vector<Eigen::Vector2d> vertices_;
};

}  // namespace scenekb::perception::detail
