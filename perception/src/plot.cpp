#include "scenekb/perception/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "cv_images.h"

namespace scenekb::perception {

namespace {

struct Range {
  double lo, hi;
};

// The plot's range, or the data's (y from 0) widened so that no point sits on the frame.
Range range_of(double lo, double hi, const Plot& plot, bool x) {
  if (lo != hi) return {lo, hi};
  lo = x ? 1e300 : 0;
  hi = x ? -1e300 : 0;
  for (const PlotSeries& s : plot.series)
    for (const Eigen::Vector2d& p : s.points) {
      lo = std::min(lo, x ? p.x() : p.y());
      hi = std::max(hi, x ? p.x() : p.y());
    }
  if (lo > hi) return {0, 1};
  if (lo == hi) return {lo - 1, hi + 1};
  const double pad = x ? 0.0 : 0.08 * (hi - lo);
  return {lo, hi + pad};
}

// A tick step of 1, 2 or 5 times a power of ten giving about `n` ticks.
double tick_step(const Range& r, int n) {
  const double raw = (r.hi - r.lo) / n;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

std::string label(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return s;
}

cv::Scalar bgr(const Rgb& c) {
  return {static_cast<double>(c[2]), static_cast<double>(c[1]), static_cast<double>(c[0])};
}

void dashed_line(cv::Mat& image, cv::Point a, cv::Point b, const cv::Scalar& color) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int dashes = std::max(1, static_cast<int>(length / 8));
  for (int k = 0; k < dashes; k += 2) {
    const double t0 = static_cast<double>(k) / dashes, t1 = static_cast<double>(k + 1) / dashes;
    cv::line(image, a + (b - a) * t0, a + (b - a) * t1, color, 2, cv::LINE_AA);
  }
}

}  // namespace

void write_plot(const std::string& path, const Plot& plot) {
  if (plot.width < 200 || plot.height < 150 || plot.width > 8000 || plot.height > 8000)
    throw std::invalid_argument("write_plot: the size must be within 200 x 150 .. 8000 x 8000");
  for (double v : {plot.x_min, plot.x_max, plot.y_min, plot.y_max})
    if (!std::isfinite(v)) throw std::invalid_argument("write_plot: a range that is not finite");
  for (const PlotSeries& s : plot.series)
    for (const Eigen::Vector2d& p : s.points)
      if (!p.allFinite()) throw std::invalid_argument("write_plot: a point that is not finite");
  cv::Mat image(plot.height, plot.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const Range x = range_of(plot.x_min, plot.x_max, plot, true);
  const Range y = range_of(plot.y_min, plot.y_max, plot, false);
  const int left = 60, right = plot.width - 20, top = 36, bottom = plot.height - 50;
  const auto pixel = [&](const Eigen::Vector2d& p) {
    return cv::Point(
        static_cast<int>(std::lround(left + (p.x() - x.lo) / (x.hi - x.lo) * (right - left))),
        static_cast<int>(std::lround(bottom - (p.y() - y.lo) / (y.hi - y.lo) * (bottom - top))));
  };
  const cv::Scalar black(0, 0, 0), grey(225, 225, 225);
  const auto text = [&](const std::string& s, cv::Point at, double scale) {
    cv::putText(image, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, black, 1, cv::LINE_AA);
  };
  // Grid and ticks.
  const double xs = tick_step(x, 8), ys = tick_step(y, 6);
  for (int n = static_cast<int>(std::ceil(x.lo / xs)); n * xs <= x.hi + 1e-9 * xs; ++n) {
    const double v = n * xs;
    const cv::Point p = pixel({v, y.lo});
    cv::line(image, {p.x, top}, {p.x, bottom}, grey, 1);
    text(label(v), {p.x - 6, bottom + 18}, 0.45);
  }
  for (int n = static_cast<int>(std::ceil(y.lo / ys)); n * ys <= y.hi + 1e-9 * ys; ++n) {
    const double v = n * ys;
    const cv::Point p = pixel({x.lo, v});
    cv::line(image, {left, p.y}, {right, p.y}, grey, 1);
    text(label(v), {8, p.y + 5}, 0.45);
  }
  cv::rectangle(image, {left, top}, {right, bottom}, black, 1);
  text(plot.title, {left, 22}, 0.55);
  text(plot.x_label, {(left + right) / 2 - 40, plot.height - 12}, 0.5);
  text(plot.y_label, {left + 6, top + 16}, 0.45);
  // The series, and a legend at the top left inside the frame.
  int legend = top + 36;
  for (const PlotSeries& s : plot.series) {
    const cv::Scalar c = bgr(s.color);
    for (std::size_t i = 1; i < s.points.size(); ++i) {
      const cv::Point a = pixel(s.points[i - 1]), b = pixel(s.points[i]);
      if (s.dashed) {
        dashed_line(image, a, b, c);
      } else {
        cv::line(image, a, b, c, 2, cv::LINE_AA);
      }
    }
    for (const Eigen::Vector2d& p : s.points) cv::circle(image, pixel(p), 4, c, cv::FILLED);
    if (s.dashed) {
      dashed_line(image, {left + 10, legend - 4}, {left + 40, legend - 4}, c);
    } else {
      cv::line(image, {left + 10, legend - 4}, {left + 40, legend - 4}, c, 2);
    }
    text(s.name, {left + 48, legend}, 0.45);
    legend += 18;
  }
  detail::write_image(path, image);
}

}  // namespace scenekb::perception
