#include "scenekb/perception/mesh.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace scenekb::perception {

TriangleMesh make_box(const Eigen::Vector3d& extents) {
  if (!(extents.array() > 0).all())
    throw std::invalid_argument("make_box: extents must be positive");
  TriangleMesh m;
  const Eigen::Vector3f h = (extents / 2).cast<float>();
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) != 0 ? h.x() : -h.x(), (i & 2) != 0 ? h.y() : -h.y(),
                            (i & 4) != 0 ? h.z() : -h.z());
  // Corner i has x from bit 0, y from bit 1, z from bit 2; each face as two triangles,
  // counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh make_cylinder(double radius, double height, int sides) {
  if (sides < 3) throw std::invalid_argument("make_cylinder: needs at least 3 sides");
  if (!(radius > 0) || !(height > 0))
    throw std::invalid_argument("make_cylinder: radius and height must be positive");
  TriangleMesh m;
  const auto h = static_cast<float>(height / 2);
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * std::numbers::pi * k / sides;
    const auto x = static_cast<float>(radius * std::cos(a));
    const auto y = static_cast<float>(radius * std::sin(a));
    m.vertices.emplace_back(x, y, -h);  // 2k: bottom rim
    m.vertices.emplace_back(x, y, h);   // 2k + 1: top rim
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0F, 0.0F, -h);
  const int top = bottom + 1;
  m.vertices.emplace_back(0.0F, 0.0F, h);
  for (int k = 0; k < sides; ++k) {
    const int n = (k + 1) % sides;
    m.triangles.emplace_back(2 * k, 2 * n, 2 * n + 1);
    m.triangles.emplace_back(2 * k, 2 * n + 1, 2 * k + 1);
    m.triangles.emplace_back(top, 2 * k + 1, 2 * n + 1);
    m.triangles.emplace_back(bottom, 2 * n, 2 * k);
  }
  return m;
}

Eigen::Vector3d extents_of(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f high = -low;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices.at(static_cast<std::size_t>(t[k]));
      low = low.cwiseMin(v);
      high = high.cwiseMax(v);
    }
  return (high - low).cast<double>();
}

}  // namespace scenekb::perception
