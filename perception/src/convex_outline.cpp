#include "convex_outline.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#include "hull_candidates.h"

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

ConvexOutline::ConvexOutline(std::vector<Eigen::Vector2d> vertices) {
  // The hull again (Andrew's monotone chain), strictly convex and counter-clockwise: a
  // hull's float rounding can leave collinear or repeated vertices, which the fan search
  // below must not see. Collinear input keeps its two ends.
  // A vertex that is not finite bounds nothing (and would break the sort's ordering).
  std::erase_if(vertices, [](const Eigen::Vector2d& v) { return !v.allFinite(); });
  drop_inner_points(vertices, [](const Eigen::Vector2d& v) { return v; });
  std::sort(vertices.begin(), vertices.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  if (vertices.size() < 3) {
    vertices_ = std::move(vertices);
    return;
  }
  std::vector<Eigen::Vector2d> hull(2 * vertices.size());
  std::size_t k = 0;
  auto turns_left = [&](const Eigen::Vector2d& p) {
    return cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]) > 0;
  };
  for (const Eigen::Vector2d& p : vertices) {  // lower chain
    while (k >= 2 && !turns_left(p)) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (auto p = vertices.rbegin() + 1; p != vertices.rend(); ++p) {  // upper chain
    while (k >= lower && !turns_left(*p)) --k;
    hull[k++] = *p;
  }
  hull.resize(k - 1);  // the last is the first again
  vertices_ = std::move(hull);
}

bool ConvexOutline::contains(const Eigen::Vector2d& p) const {
  const std::size_t n = vertices_.size();
  if (n == 0) return false;
  if (n < 3) return on_segment(vertices_.front(), vertices_.back(), p);  // collinear outline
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
