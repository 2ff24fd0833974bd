#include "segment_box.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "hull_candidates.h"

namespace scenekb::perception::detail {

namespace {

// Mean colour in HSV. Hue is an angle, so it is averaged as a unit vector weighted by
// saturation (a grey pixel has no hue to contribute).
Eigen::Vector3d mean_hsv(const RgbdFrame& frame, const std::vector<int>& indices) {
  cv::Mat rgb(static_cast<int>(indices.size()), 1, CV_8UC3);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Rgb& c = frame.colors[indices[k]];
    rgb.at<cv::Vec3b>(static_cast<int>(k), 0) = cv::Vec3b(c[0], c[1], c[2]);
  }
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV_FULL);  // H, S, V all 0..255
  // Hue takes 256 values: their unit vectors, once.
  static const std::array<Eigen::Vector2d, 256> kHueVector = [] {
    std::array<Eigen::Vector2d, 256> v;
    for (std::size_t h = 0; h < v.size(); ++h) {
      const double angle = static_cast<double>(h) / 256.0 * 2 * std::numbers::pi;
      v[h] = Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    return v;
  }();
  double hx = 0, hy = 0, s = 0, v = 0;
  for (int k = 0; k < hsv.rows; ++k) {
    const cv::Vec3b p = hsv.at<cv::Vec3b>(k, 0);
    const double saturation = p[1] / 255.0;
    hx += saturation * kHueVector[p[0]].x();
    hy += saturation * kHueVector[p[0]].y();
    s += saturation;
    v += p[2] / 255.0;
  }
  const double n = std::max<double>(1, hsv.rows);
  double hue = std::atan2(hy, hx) * 180.0 / std::numbers::pi;
  if (hue < 0) hue += 360.0;
  return {hue, s / n, v / n};
}

// The q-quantile of `values` (nearest rank), reordering them; 0 for none.
double quantile(std::vector<double>& values, double q) {
  if (values.empty()) return 0;
  const auto rank =
      static_cast<std::size_t>(std::lround(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank),
                   values.end());
  return values[rank];
}

}  // namespace

FoundSegment describe_segment(const RgbdFrame& frame, const Table& table, std::vector<int> indices,
                              const SegmenterOptions& options) {
  FoundSegment found;
  std::vector<cv::Point2f> footprint;
  footprint.reserve(indices.size());
  std::vector<double> heights;
  heights.reserve(indices.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d p = frame.points[i].cast<double>();
    sum += p;
    const Eigen::Vector3d q = table.table_from_camera * p;
    footprint.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
    heights.push_back(q.z());
  }
  double low = quantile(heights, options.height_quantile);
  const double high = quantile(heights, 1.0 - options.height_quantile);
  if (options.complete_to_table && low < options.min_height + options.cluster_tolerance) low = 0;
  found.camera_centroid = sum / static_cast<double>(std::max<std::size_t>(1, indices.size()));
  // The rectangle depends on the footprint's hull alone, which OpenCV finds by sorting.
  drop_inner_points(footprint, [](const cv::Point2f& p) { return Eigen::Vector2d(p.x, p.y); });
  const cv::RotatedRect box = cv::minAreaRect(footprint);
  const double yaw = box.angle * std::numbers::pi / 180.0;
  kb::Segment& s = found.segment;
  s.centroid = Eigen::Vector3d(box.center.x, box.center.y, (low + high) / 2);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  s.extents = Eigen::Vector3d(box.size.width, box.size.height, high - low);
  s.points = static_cast<long>(indices.size());
  s.hsv = mean_hsv(frame, indices);
  found.indices = std::move(indices);
  return found;
}

}  // namespace scenekb::perception::detail
