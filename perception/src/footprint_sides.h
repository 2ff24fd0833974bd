// A box's footprint as two numbers that do not depend on which horizontal axis is which: the
// comparisons of a model's box with a segment's (the LINE-MOD&HS gate, the segment
// classifier). Internal to perception/.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace scenekb::perception::detail {

/// The sides of a box's footprint (extents x and y), longer first.
inline Eigen::Vector2d footprint_sides(const Eigen::Vector3d& extents) {
  return {std::max(extents.x(), extents.y()), std::min(extents.x(), extents.y())};
}

}  // namespace scenekb::perception::detail
