// Reading point clouds from PCD files (PCL's format, through PCL's reader): the real
// captures in ../shared/data (mOSD, PCL's test data) and what other tools save.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

struct LabelledFrame {
  RgbdFrame frame;
  /// One per point when the file has a `label` field (mOSD's ground truth), else empty.
  std::vector<std::uint32_t> labels;
};

/// Reads a PCD file with x, y, z and (optionally) rgb or rgba and label fields. A cloud of
/// 640x480 (or 320x240) points gets the Kinect's intrinsics scaled to its size; other
/// organized sizes get none. The points come in the sensor's frame: a VIEWPOINT other than
/// the identity (the sensor's pose in the file's frame) is undone. Points at zero depth or
/// behind the sensor are made NaN.
/// @throws PerceptionError naming the file if it cannot be read or has no x, y, z.
LabelledFrame read_pcd(const std::string& path);

}  // namespace scenekb::perception
