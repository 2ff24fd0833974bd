#include "rasterizer.h"

#include <algorithm>
#include <cmath>

namespace scenekb::perception::detail {

Raster::Raster(int w, int h)
    : width(w),
      height(h),
      depth(static_cast<std::size_t>(w) * h, 0.0F),
      owner(static_cast<std::size_t>(w) * h, 0),
      normal(static_cast<std::size_t>(w) * h, Eigen::Vector3f::Zero()),
      albedo(static_cast<std::size_t>(w) * h, Eigen::Vector3f::Zero()) {}

void Raster::clear() {
  std::fill(depth.begin(), depth.end(), 0.0F);
  std::fill(owner.begin(), owner.end(), 0);
}

void draw_triangle(Raster& raster, const Intrinsics& k, const Eigen::Vector3f (&v)[3],
                   const Eigen::Vector3f (&albedo)[3], int owner, float near) {
  if (v[0].z() < near || v[1].z() < near || v[2].z() < near) return;
  Eigen::Vector3f n = (v[1] - v[0]).cross(v[2] - v[0]);
  if (n.squaredNorm() == 0) return;
  n.normalize();
  if (n.dot(v[0]) > 0) n = -n;  // two-sided: the face the camera sees
  // Screen positions.
  float px[3], py[3];
  for (int i = 0; i < 3; ++i) {
    px[i] = static_cast<float>(k.fx * v[i].x() / v[i].z() + k.cx);
    py[i] = static_cast<float>(k.fy * v[i].y() / v[i].z() + k.cy);
  }
  const float area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
  if (std::abs(area) < 1e-12F) return;
  const int u0 = std::max(0, static_cast<int>(std::floor(std::min({px[0], px[1], px[2]}))));
  const int u1 =
      std::min(raster.width - 1, static_cast<int>(std::ceil(std::max({px[0], px[1], px[2]}))));
  const int v0 = std::max(0, static_cast<int>(std::floor(std::min({py[0], py[1], py[2]}))));
  const int v1 =
      std::min(raster.height - 1, static_cast<int>(std::ceil(std::max({py[0], py[1], py[2]}))));
  const float inv_z[3] = {1.0F / v[0].z(), 1.0F / v[1].z(), 1.0F / v[2].z()};
  for (int y = v0; y <= v1; ++y) {
    for (int x = u0; x <= u1; ++x) {
      const float sx = static_cast<float>(x), sy = static_cast<float>(y);
      // Barycentric weights of the pixel centre.
      const float w0 = ((px[1] - sx) * (py[2] - sy) - (px[2] - sx) * (py[1] - sy)) / area;
      const float w1 = ((px[2] - sx) * (py[0] - sy) - (px[0] - sx) * (py[2] - sy)) / area;
      const float w2 = 1.0F - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      const float iz = w0 * inv_z[0] + w1 * inv_z[1] + w2 * inv_z[2];
      const float z = 1.0F / iz;
      const std::size_t i = static_cast<std::size_t>(y) * raster.width + x;
      if (raster.depth[i] != 0 && raster.depth[i] <= z) continue;
      raster.depth[i] = z;
      raster.owner[i] = owner;
      raster.normal[i] = n;
      // Perspective-correct colour.
      raster.albedo[i] =
          (w0 * inv_z[0] * albedo[0] + w1 * inv_z[1] * albedo[1] + w2 * inv_z[2] * albedo[2]) * z;
    }
  }
}

}  // namespace scenekb::perception::detail
