// Akl and Toussaint's filter for convex hulls: most points of a region lie well inside the
// octagon spanned by its extreme points in eight directions, so they are neither vertices of
// the hull nor on its border, and a hull algorithm (a sort, O(n log n)) need not see them.
// Internal to perception/; plain Eigen.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace scenekb::perception::detail {

/// Removes from `points` those strictly inside the octagon of their extremes in x, y, x + y
/// and x - y, by more than a rounding margin, keeping the order of the rest; nothing on the
/// hull's border is removed. The convex hull
/// of what is left is the hull of all of them, vertex for vertex. `xy(p)` is p's position as
/// an Eigen::Vector2d. Points that are not finite are kept (and make the filter keep all).
template <class Point, class Xy>
void drop_inner_points(std::vector<Point>& points, Xy xy) {
  if (points.size() < 16) return;
  // Directions counter-clockwise from +x: each extreme maximises its direction's dot.
  static constexpr std::array<std::array<double, 2>, 8> kDirections = {
      {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}}};
  std::array<Eigen::Vector2d, 8> extreme;
  extreme.fill(xy(points.front()));
  std::array<double, 8> best;
  best.fill(-INFINITY);
  for (const Point& p : points) {
    const Eigen::Vector2d v = xy(p);
    if (!v.allFinite()) return;
    for (std::size_t k = 0; k < kDirections.size(); ++k) {
      const double dot = kDirections[k][0] * v.x() + kDirections[k][1] * v.y();
      if (dot > best[k]) {
        best[k] = dot;
        extreme[k] = v;
      }
    }
  }
  // The extremes in this order go round the hull counter-clockwise: a convex polygon inside
  // it (with repeats where one point is extreme in several directions).
  std::array<Eigen::Vector2d, 8> polygon;
  std::size_t n = 0;
  for (const Eigen::Vector2d& v : extreme)
    if (n == 0 || v != polygon[n - 1]) polygon[n++] = v;
  while (n > 1 && polygon[n - 1] == polygon[0]) --n;
  if (n < 3) return;
  // A point is dropped only when it is left of every edge by more than rounding could move
  // a hull algorithm's own orientation test: a margin relative to the edge's length and the
  // cloud's size (which bounds the distance from the edge's start). 1e-6 is above what
  // differences taken in floats can err by (OpenCV's hull for minAreaRect takes them so:
  // about 6e-8 relative), and far above doubles'. Clouds so small or so large that the
  // products leave doubles' normal range are left whole.
  constexpr double kMargin = 1e-6;
  Eigen::Vector2d low = polygon[0], high = polygon[0];
  for (std::size_t k = 1; k < n; ++k) {
    low = low.cwiseMin(polygon[k]);
    high = high.cwiseMax(polygon[k]);
  }
  const double size = (high - low).norm();  // the extremes bound every point
  if (!(size > 1e-100 && size < 1e100)) return;
  std::array<Eigen::Vector2d, 8> edge;
  std::array<double, 8> least;
  for (std::size_t k = 0; k < n; ++k) {
    edge[k] = polygon[(k + 1) % n] - polygon[k];
    least[k] = kMargin * edge[k].norm() * size;
  }
  auto well_inside = [&](const Point& p) {
    const Eigen::Vector2d v = xy(p);
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d to = v - polygon[k];
      if (!(edge[k].x() * to.y() - edge[k].y() * to.x() > least[k])) return false;
    }
    return true;
  };
  std::erase_if(points, well_inside);
}

}  // namespace scenekb::perception::detail
