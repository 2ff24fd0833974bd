#include "cv_images.h"

#include <cmath>

namespace scenekb::perception::detail {

cv::Mat bgr_image(const RgbdFrame& frame) {
  cv::Mat image(frame.height, frame.width, CV_8UC3);
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const Rgb& c = frame.colors[static_cast<std::size_t>(v) * frame.width + u];
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(c[2], c[1], c[0]);
    }
  return image;
}

cv::Mat depth_image(const RgbdFrame& frame, double scale) {
  cv::Mat depth(frame.height, frame.width, CV_16UC1);
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const float z = frame.points[static_cast<std::size_t>(v) * frame.width + u].z();
      depth.at<std::uint16_t>(v, u) =
          std::isfinite(z) ? cv::saturate_cast<std::uint16_t>(z / scale) : 0;
    }
  return depth;
}

}  // namespace scenekb::perception::detail
