// Between RgbdFrame (plain data) and OpenCV images. Internal to perception/.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception::detail {

/// The frame's colours as an 8-bit BGR image (OpenCV's order), of the pixels in `region`
/// (the whole frame when it is empty; it must lie inside the frame). The frame must be
/// organized.
cv::Mat bgr_image(const RgbdFrame& frame, cv::Rect region = {});

/// The frame's depth as a 16-bit image in units of `scale` metres (0.001: millimetres, what
/// cv::linemod reads), 0 where there is none; of `region`, as for bgr_image.
cv::Mat depth_image(const RgbdFrame& frame, double scale = 0.001, cv::Rect region = {});

/// Writes an image in the format its extension names. @throws PerceptionError naming the
/// file.
void write_image(const std::string& path, const cv::Mat& image);

}  // namespace scenekb::perception::detail
