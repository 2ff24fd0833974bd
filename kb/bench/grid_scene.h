// The benchmarks' scene: N cubes on a grid 10 cm apart under an overhead camera that sees
// them all, and frames that recognise (and segment) ten of them, a little moved.
#pragma once

#include <cmath>
#include <vector>

#include "scenekb/kb/observations.h"

namespace scenekb::kb::bench {

inline CameraPose overhead_camera() {
  // 2.5 m above the middle of the grid, looking straight down: every object in view.
  CameraPose c;
  c.position = {0, 0, 2.5};
  c.orientation = Eigen::Quaterniond(0, 1, 0, 0);  // +z of the camera is -z of the world
  c.horizontal_fov_deg = 120;
  c.vertical_fov_deg = 120;
  return c;
}

// Object i of n on a square grid, 10 cm apart, centred on the origin.
inline Eigen::Vector3d grid(int i, int n) {
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  const int column = i % side - side / 2;
  const int row = i / side - side / 2;
  return {0.1 * column, 0.1 * row, 0.025};
}

inline Recognition recognition(const Eigen::Vector3d& at, int i) {
  static const char* const kColors[] = {"red", "green", "blue", "yellow"};
  Recognition r;
  r.source = "linemod_hs";
  r.type = "cube";
  r.color = kColors[i % 4];
  r.size = "small";
  r.position = at;
  r.extents = {0.05, 0.05, 0.05};
  r.similarity = 0.97;
  return r;
}

// Frame `step` of the stream: the camera, then 10 consecutive objects of the grid, each
// recognised a little moved (a jitter of -2, 0 or +2 mm in x, so poses really change) and
// covered by a segment, then a tick.
inline void make_frame(std::vector<Observation>& frame, int step, int n, double t) {
  frame.clear();
  frame.push_back({t, overhead_camera()});
  for (int k = 0; k < 10; ++k) {
    const int i = (step * 10 + k) % n;
    Eigen::Vector3d at = grid(i, n);
    at.x() += 0.002 * ((step + k) % 3 - 1);
    frame.push_back({t, recognition(at, i)});
    Segment s;
    s.centroid = at;
    s.extents = {0.06, 0.06, 0.06};
    s.points = 800;
    frame.push_back({t, s});
  }
  frame.push_back({t, Tick{}});
}

}  // namespace scenekb::kb::bench
