// Line plots as PNG images, drawn with OpenCV: what `scenekb experiment` draws its figures
// with (the paper's Fig. 6 style: a measure against the blocks placed, a line a variant),
// so that the project makes its own plots with what it already links.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

struct PlotSeries {
  std::string name;
  Rgb color{0, 0, 0};
  std::vector<Eigen::Vector2d> points;  // drawn in order, joined by lines, each marked
  bool dashed = false;
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  /// The axes' ranges; where both ends are equal, the data's (with 0 in y).
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  int width = 640, height = 420;
};

/// Writes the plot. @throws PerceptionError naming the file that cannot be written;
/// std::invalid_argument for a size below 200 x 150 or above 8000 x 8000, or a point or a
/// range that is not finite.
void write_plot(const std::string& path, const Plot& plot);

}  // namespace scenekb::perception
