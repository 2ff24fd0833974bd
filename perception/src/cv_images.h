// Between RgbdFrame (plain data) and OpenCV images. Internal to perception/.
#pragma once

#include <opencv2/core.hpp>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception::detail {

/// The frame's colours as an 8-bit BGR image (OpenCV's order). The frame must be organized.
cv::Mat bgr_image(const RgbdFrame& frame);

/// The frame's depth as a 16-bit image in units of `scale` metres (0.001: millimetres, what
/// cv::linemod reads), 0 where there is none.
cv::Mat depth_image(const RgbdFrame& frame, double scale = 0.001);

}  // namespace scenekb::perception::detail
