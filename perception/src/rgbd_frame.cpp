#include "scenekb/perception/rgbd_frame.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace scenekb::perception {

namespace {
double full_angle_deg(double half_extent_px, double focal_px) {
  return 2.0 * std::atan(half_extent_px / focal_px) * 180.0 / std::numbers::pi;
}
}  // namespace

std::string frame_problem(const RgbdFrame& frame) {
  if (frame.width < 0 || frame.height < 0)
    return "a negative size, " + std::to_string(frame.width) + "x" + std::to_string(frame.height);
  const auto pixels =
      static_cast<std::uint64_t>(frame.width) * static_cast<std::uint64_t>(frame.height);
  if (pixels != frame.points.size())
    return "a " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
           " frame with " + std::to_string(frame.points.size()) + " points";
  if (frame.colors.size() != frame.points.size())
    return std::to_string(frame.points.size()) + " points but " +
           std::to_string(frame.colors.size()) + " colours";
  if (frame.intrinsics &&
      (frame.intrinsics->width != frame.width || frame.intrinsics->height != frame.height))
    return "intrinsics of a " + std::to_string(frame.intrinsics->width) + "x" +
           std::to_string(frame.intrinsics->height) + " image for a " +
           std::to_string(frame.width) + "x" + std::to_string(frame.height) + " frame";
  return {};
}

void require_valid(const RgbdFrame& frame, const char* caller) {
  if (std::string problem = frame_problem(frame); !problem.empty())
    throw std::invalid_argument(std::string(caller) + ": " + problem);
}

double Intrinsics::horizontal_fov_deg() const { return full_angle_deg(width / 2.0, fx); }
double Intrinsics::vertical_fov_deg() const { return full_angle_deg(height / 2.0, fy); }

std::optional<Eigen::Vector2d> Intrinsics::project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0) || !p.allFinite()) return std::nullopt;
  return Eigen::Vector2d(cx + fx * p.x() / p.z(), cy + fy * p.y() / p.z());
}

RgbdFrame frame_from_depth(const Intrinsics& intrinsics, const std::vector<float>& depth_m,
                           std::vector<Rgb> colors) {
  const auto pixels =
      static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  if (intrinsics.width <= 0 || intrinsics.height <= 0)
    throw std::invalid_argument("frame_from_depth: the image size must be positive");
  if (depth_m.size() != pixels || colors.size() != pixels)
    throw std::invalid_argument("frame_from_depth: " + std::to_string(depth_m.size()) +
                                " depths and " + std::to_string(colors.size()) + " colours for a " +
                                std::to_string(intrinsics.width) + "x" +
                                std::to_string(intrinsics.height) + " image");
  RgbdFrame frame;
  frame.width = intrinsics.width;
  frame.height = intrinsics.height;
  frame.intrinsics = intrinsics;
  frame.colors = std::move(colors);
  frame.points.resize(pixels);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * intrinsics.width + u;
      const float z = depth_m[i];
      if (!(z > 0) || !std::isfinite(z)) {
        frame.points[i] = Eigen::Vector3f(nan, nan, nan);
        continue;
      }
      frame.points[i] =
          Eigen::Vector3f(static_cast<float>((u - intrinsics.cx) * z / intrinsics.fx),
                          static_cast<float>((v - intrinsics.cy) * z / intrinsics.fy), z);
    }
  }
  return frame;
}

}  // namespace scenekb::perception
