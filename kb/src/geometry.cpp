// Oriented boxes: corners, footprints as convex polygons (monotone chain), their intersection
// (Sutherland-Hodgman clipping of one convex polygon by another) and their distance.
#include "scenekb/kb/geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace scenekb::kb {

namespace {

using Point = Eigen::Vector2d;
using Polygon = std::vector<Point>;  // counter-clockwise, no repeated first point

std::array<Eigen::Vector3d, 8> corners(const OrientedBox& box) {
  const Eigen::Matrix3d r = box.orientation.normalized().toRotationMatrix();
  const Eigen::Vector3d half = box.extents / 2;
  std::array<Eigen::Vector3d, 8> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) != 0 ? 1 : -1, (i & 2) != 0 ? 1 : -1, (i & 4) != 0 ? 1 : -1);
    out[static_cast<std::size_t>(i)] = box.centre + r * sign.cwiseProduct(half);
  }
  return out;
}

double cross(const Point& o, const Point& a, const Point& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain: the convex hull, counter-clockwise.
Polygon hull(std::vector<Point> points) {
  std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  Polygon h(2 * points.size());
  std::size_t k = 0;
  for (const Point& p : points) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], points[i]) <= 0) --k;
    h[k++] = points[i];
  }
  h.resize(k - 1);
  return h;
}

Polygon footprint(const OrientedBox& box) {
  std::vector<Point> points;
  for (const Eigen::Vector3d& c : corners(box)) points.emplace_back(c.x(), c.y());
  return hull(std::move(points));
}

double area(const Polygon& p) {
  double twice = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point& a = p[i];
    const Point& b = p[(i + 1) % p.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return std::abs(twice) / 2;
}

// `subject` clipped to the convex, counter-clockwise `clip`.
Polygon intersection(Polygon subject, const Polygon& clip) {
  for (std::size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    const Point& a = clip[i];
    const Point& b = clip[(i + 1) % clip.size()];
    Polygon kept;
    for (std::size_t j = 0; j < subject.size(); ++j) {
      const Point& p = subject[j];
      const Point& q = subject[(j + 1) % subject.size()];
      const double sp = cross(a, b, p);
      const double sq = cross(a, b, q);
      if (sp >= 0) kept.push_back(p);
      if ((sp >= 0) != (sq >= 0)) kept.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    subject = std::move(kept);
  }
  return subject;
}

double segment_distance(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double length = ab.squaredNorm();
  const double t = length == 0 ? 0 : std::clamp((p - a).dot(ab) / length, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

bool inside(const Polygon& polygon, const Point& p) {
  if (polygon.size() < 3) return false;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (cross(polygon[i], polygon[(i + 1) % polygon.size()], p) < 0) return false;
  }
  return true;
}

}  // namespace

double bottom_z(const OrientedBox& box) {
  double z = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& c : corners(box)) z = std::min(z, c.z());
  return z;
}

double top_z(const OrientedBox& box) {
  double z = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& c : corners(box)) z = std::max(z, c.z());
  return z;
}

double footprint_overlap(const OrientedBox& a, const OrientedBox& b) {
  const Polygon fa = footprint(a);
  const Polygon fb = footprint(b);
  const double smaller = std::min(area(fa), area(fb));
  if (fa.size() < 3 || fb.size() < 3 || smaller <= 0) return 0;
  const Polygon both = intersection(fa, fb);
  return both.size() < 3 ? 0 : std::min(1.0, area(both) / smaller);
}

double footprint_gap(const OrientedBox& a, const OrientedBox& b) {
  const Polygon fa = footprint(a);
  const Polygon fb = footprint(b);
  if (fa.empty() || fb.empty()) return std::numeric_limits<double>::infinity();
  // Overlapping (or one inside the other): no gap.
  if (inside(fa, fb.front()) || inside(fb, fa.front())) return 0;
  if (fa.size() >= 3 && fb.size() >= 3 && intersection(fa, fb).size() >= 3) return 0;
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < fa.size(); ++i) {
    for (std::size_t j = 0; j < fb.size(); ++j) {
      gap = std::min({gap, segment_distance(fa[i], fb[j], fb[(j + 1) % fb.size()]),
                      segment_distance(fb[j], fa[i], fa[(i + 1) % fa.size()])});
    }
  }
  return gap;
}

bool contains(const OrientedBox& box, const Eigen::Vector3d& point) {
  const Eigen::Vector3d local = box.orientation.normalized().conjugate() * (point - box.centre);
  const Eigen::Vector3d half = box.extents / 2;
  constexpr double kSlack = 1e-12;  // a point on a face counts as inside
  return (local.cwiseAbs() - half).maxCoeff() <= kSlack;
}

Eigen::Vector3d in_camera_frame(const FieldOfView& view, const Eigen::Vector3d& point) {
  return view.orientation.normalized().conjugate() * (point - view.position);
}

bool in_view(const FieldOfView& view, const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = in_camera_frame(view, point);
  if (p.z() < view.near || p.z() > view.far) return false;
  constexpr double kDegree = M_PI / 180;
  const double half_h = (view.horizontal_deg / 2 - view.margin_deg) * kDegree;
  const double half_v = (view.vertical_deg / 2 - view.margin_deg) * kDegree;
  if (half_h <= 0 || half_v <= 0) return false;
  return std::abs(std::atan2(p.x(), p.z())) <= half_h &&
         std::abs(std::atan2(p.y(), p.z())) <= half_v;
}

}  // namespace scenekb::kb
