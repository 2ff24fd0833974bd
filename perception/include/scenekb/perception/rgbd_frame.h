// What a camera delivers, as plain data (no PCL or OpenCV in this header): registered colour
// and 3D points, pixel by pixel. Readers (pcd.h) and the synthetic camera fill it in; the
// segmenter and the recognisers read it.
//
// Frame: the camera's, metres; x right, y down, z along the optical axis (as PCL and OpenCV
// have it). A pixel without depth has a NaN point and keeps its colour.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace scenekb::perception {

/// A pinhole camera. The defaults are the Kinect/Xtion's at 640x480 (as in the mOSD captures).
struct Intrinsics {
  double fx = 525.0, fy = 525.0;
  double cx = 319.5, cy = 239.5;
  int width = 640, height = 480;
  /// Full field of view, degrees.
  [[nodiscard]] double horizontal_fov_deg() const;
  [[nodiscard]] double vertical_fov_deg() const;
  /// The pixel (column, row) where a point of the camera frame appears; none for a point
  /// not in front of the camera. Not clipped to the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point) const;
};

using Rgb = std::array<std::uint8_t, 3>;

struct RgbdFrame {
  /// Organized when height > 1: pixel (u, v) is index v * width + u. An unorganized cloud
  /// has height 1 and no intrinsics.
  int width = 0, height = 0;
  std::optional<Intrinsics> intrinsics;
  std::vector<Eigen::Vector3f> points;  // camera frame; NaN where there is no depth
  std::vector<Rgb> colors;

  [[nodiscard]] bool organized() const { return height > 1; }
  [[nodiscard]] std::size_t size() const { return points.size(); }
};

/// Why code that indexes the frame by pixel could not read it safely, or empty if it can: a
/// negative width or height, width x height other than the number of points, points and
/// colours of different counts, or intrinsics of another image size. A frame is plain data
/// that anyone can fill in; every function that takes one checks it first.
[[nodiscard]] std::string frame_problem(const RgbdFrame& frame);
/// @throws std::invalid_argument "`caller`: `frame_problem(frame)`" if there is a problem.
void require_valid(const RgbdFrame& frame, const char* caller);

/// Builds the frame of a depth image (metres, 0 or NaN where missing) and its registered
/// colour image, both `intrinsics.width` x `intrinsics.height`, row by row.
/// @throws std::invalid_argument if the sizes do not match.
RgbdFrame frame_from_depth(const Intrinsics& intrinsics, const std::vector<float>& depth_m,
                           std::vector<Rgb> colors);

}  // namespace scenekb::perception
