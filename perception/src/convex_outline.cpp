#include "convex_outline.h"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace scenekb::perception::detail {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool on_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  if (cross(b - a, p - a) != 0) return false;
  return p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) &&
         p.y() >= std::min(a.y(), b.y()) && p.y() <= std::max(a.y(), b.y());
}

}  // namespace

ConvexOutline::ConvexOutline(std::vector<Eigen::Vector2d> vertices)
    : vertices_(std::move(vertices)) {
  double twice_area = 0;
  for (std::size_t k = 0; k < vertices_.size(); ++k)
    twice_area += cross(vertices_[k], vertices_[(k + 1) % vertices_.size()]);
  if (twice_area < 0) std::reverse(vertices_.begin(), vertices_.end());  // counter-clockwise
}

bool ConvexOutline::contains(const Eigen::Vector2d& p) const {
  const std::size_t n = vertices_.size();
  if (n == 0) return false;
  if (n < 3) return on_segment(vertices_.front(), vertices_.back(), p);
  const Eigen::Vector2d& origin = vertices_[0];
  const Eigen::Vector2d d = p - origin;
  if (cross(vertices_[1] - origin, d) < 0 || cross(vertices_[n - 1] - origin, d) > 0) return false;
  // The last k in 1..n-2 with p left of (or on) the ray from the origin through vertex k.
  std::size_t low = 1, high = n - 2;
  while (low < high) {
    const std::size_t mid = (low + high + 1) / 2;
    if (cross(vertices_[mid] - origin, d) >= 0)
      low = mid;
    else
      high = mid - 1;
  }
  return cross(vertices_[low + 1] - vertices_[low], p - vertices_[low]) >= 0;
}

}  // namespace scenekb::perception::detail
