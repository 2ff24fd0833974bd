// A z-buffer rasterizer of triangles, pixel centres sampled, depth interpolated
// perspective-correctly. Internal to perception/.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception::detail {

struct Raster {
  Raster(int width, int height);
  /// Empties it for the next frame, keeping its storage.
  void clear();
  int width, height;
  std::vector<float> depth;             // 0 where nothing was drawn
  std::vector<int> owner;               // the id drawn at each pixel (0: nothing)
  std::vector<Eigen::Vector3f> normal;  // camera frame, facing the camera
  std::vector<Eigen::Vector3f> albedo;  // 0..1 per channel
};

/// Draws one triangle given in camera coordinates (z forward). Triangles with a vertex
/// nearer than `near` are skipped (no clipping: a tabletop camera never stands in a mesh).
void draw_triangle(Raster& raster, const Intrinsics& k, const Eigen::Vector3f (&v)[3],
                   const Eigen::Vector3f (&albedo)[3], int owner, float near = 0.05F);

}  // namespace scenekb::perception::detail
