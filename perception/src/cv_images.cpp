#include "cv_images.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "scenekb/perception/errors.h"

namespace scenekb::perception::detail {

namespace {

cv::Rect or_whole(const RgbdFrame& frame, cv::Rect region) {
  return region.empty() ? cv::Rect(0, 0, frame.width, frame.height) : region;
}

}  // namespace

cv::Mat bgr_image(const RgbdFrame& frame, cv::Rect region) {
  const cv::Rect r = or_whole(frame, region);
  cv::Mat image(r.height, r.width, CV_8UC3);
  for (int v = 0; v < r.height; ++v) {
    const Rgb* from = frame.colors.data() + static_cast<std::size_t>(v + r.y) * frame.width + r.x;
    auto* to = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < r.width; ++u) to[u] = cv::Vec3b(from[u][2], from[u][1], from[u][0]);
  }
  return image;
}

cv::Mat depth_image(const RgbdFrame& frame, double scale, cv::Rect region) {
  const cv::Rect r = or_whole(frame, region);
  cv::Mat depth(r.height, r.width, CV_16UC1);
  for (int v = 0; v < r.height; ++v) {
    const Eigen::Vector3f* from =
        frame.points.data() + static_cast<std::size_t>(v + r.y) * frame.width + r.x;
    auto* to = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < r.width; ++u) {
      const float z = from[u].z();
      to[u] = std::isfinite(z) ? cv::saturate_cast<std::uint16_t>(z / scale) : 0;
    }
  }
  return depth;
}

void write_image(const std::string& path, const cv::Mat& image) {
  bool written = false;
  try {
    written = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw PerceptionError(path, e.what());
  }
  if (!written) throw PerceptionError(path, "cannot write the image (is the extension known?)");
}

}  // namespace scenekb::perception::detail
