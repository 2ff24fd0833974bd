// What the world model's tests share: a camera that looks at a point, and relations as words.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/kb/world_model.h"

namespace scenekb::kb::test {

/// The orientation of a camera at `from` looking at `at` (x right, y down in the image).
inline Eigen::Quaterniond looking_at(const Eigen::Vector3d& from, const Eigen::Vector3d& at) {
  const Eigen::Vector3d z = (at - from).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return Eigen::Quaterniond(r);
}

/// The camera 0.6 m in front of the table and 0.5 m up, looking at the origin.
inline CameraPose camera_at_the_table() {
  CameraPose c;
  c.position = {0, -0.6, 0.5};
  c.orientation = looking_at(c.position, {0, 0, 0});
  return c;
}

/// A small cube of `color` with its centre at (x, y, z), as LINE-MOD&HS reports it.
inline Recognition small_cube(const char* color, double x, double y, double z) {
  Recognition r;
  r.source = "linemod_hs";
  r.type = "cube";
  r.color = color;
  r.size = "small";
  r.position = {x, y, z};
  r.extents = {0.05, 0.05, 0.05};
  r.similarity = 0.97;
  return r;
}

/// A relation as its name and arguments' text: {"on", "obj2", "obj1"}.
using Words = std::vector<std::string>;

inline Words words(const Relation& r) {
  Words w{r.name};
  for (const engine::Constant& a : r.args) w.push_back(a.to_text());
  return w;
}

inline std::vector<Words> relation_words(const WorldModel& model) {
  std::vector<Words> out;
  for (const Relation& r : model.relations()) out.push_back(words(r));
  return out;
}

}  // namespace scenekb::kb::test
