// What the camera shows at a point of the table frame: the test behind amodal completion
// (hidden_bottoms.h, hidden_middles.h), where a box is carried on over space the camera
// cannot see and stopped where it sees something else. Internal to perception/.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception::detail {

/// Who owns each pixel of the frame: a segment (its index in `segments` + 1), the table
/// (-1), or nothing (0).
std::vector<int> pixel_owners(const RgbdFrame& frame, const Table& table,
                              const std::vector<FoundSegment>& segments);

enum class Sight {
  kUnknown,  ///< outside the image, or no depth where it projects
  kHidden,   ///< something nearer the camera is seen in front of it
  kSurface,  ///< a surface is seen where it is (within the tolerance); the pixel's owner says whose
  kThrough,  ///< something farther is seen: the point is free space
};

struct Look {
  Sight sight = Sight::kUnknown;
  int owner = 0;  ///< of the pixel seen (pixel_owners), for kHidden and kSurface
};

/// What the camera sees at `point` (table frame): needs an organized frame with intrinsics
/// (else kUnknown). `table.table_from_camera` places the camera.
Look look_at(const RgbdFrame& frame, const Eigen::Isometry3d& camera_from_table,
             const std::vector<int>& owners, const Eigen::Vector3d& point, double tolerance);

}  // namespace scenekb::perception::detail
