// Models of coloured blocks and a small view sphere, for tests that train LINE-MOD.
#pragma once

#include <memory>
#include <string>

#include "scenekb/perception/linemod.h"

namespace scenekb::perception::testing {

/// A 5 cm cube model named "cube_<color>".
inline ObjectModel cube(const std::string& color, Rgb rgb) {
  ObjectModel m;
  m.name = "cube_" + color;
  m.type = "cube";
  m.color = color;
  m.size = "small";
  m.shape = "box";
  m.mesh = std::make_shared<const TriangleMesh>(make_box({0.05, 0.05, 0.05}));
  m.rgb = rgb;
  m.extents = Eigen::Vector3d(0.05, 0.05, 0.05);
  return m;
}

/// Few views, so that training takes a second: the head's default view of the table's
/// centre is at about 40 degrees of elevation and 0.93 m.
inline ViewSphere quick_views() {
  ViewSphere v;
  v.azimuths = 8;
  v.elevations_deg = {35.0, 45.0};
  v.distances_m = {0.85, 1.0};
  return v;
}

}  // namespace scenekb::perception::testing
