#include "settle_hues.h"

#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>

#include <Eigen/Core>

#include "hue.h"

namespace scenekb::perception::detail {

namespace {

std::optional<double> hue_of(const Rgb& c, const SegmenterOptions& options) {
  const Hsv h = hsv_of(c[0], c[1], c[2]);
  if (h.saturation < options.color_split_min_saturation || h.value < kLeastHuedValue)
    return std::nullopt;
  return h.hue;
}

struct PartSummary {
  std::optional<double> hue;
  Eigen::AlignedBox3f box;  // of its points, camera frame
};

PartSummary summarise(const RgbdFrame& frame, const std::vector<int>& part,
                      const SegmenterOptions& options) {
  PartSummary s;
  double x = 0, y = 0;
  std::size_t hued = 0;
  for (int i : part) {
    s.box.extend(frame.points[i]);
    if (const std::optional<double> h = hue_of(frame.colors[i], options)) {
      x += std::cos(*h * std::numbers::pi / 180);
      y += std::sin(*h * std::numbers::pi / 180);
      ++hued;
    }
  }
  // A part whose points are mostly without hue has none to settle by.
  if (2 * hued >= part.size() && hued > 0) {
    double h = std::atan2(y, x) * 180 / std::numbers::pi;
    s.hue = h < 0 ? h + 360 : h;
  }
  return s;
}

}  // namespace

void settle_hues(const RgbdFrame& frame, std::vector<std::vector<int>>& parts,
                 const SegmenterOptions& options) {
  if (parts.size() < 2 || options.color_split_hue_deg <= 0) return;
  std::vector<PartSummary> summary;
  summary.reserve(parts.size());
  for (const std::vector<int>& part : parts) summary.push_back(summarise(frame, part, options));
  const auto reach = static_cast<float>(options.cluster_tolerance);
  const double apart = options.color_split_hue_deg;

  std::vector<std::vector<int>> settled(parts.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    settled[k].reserve(parts[k].size());
    for (int i : parts[k]) {
      std::size_t home = k;
      const std::optional<double> h = hue_of(frame.colors[i], options);
      if (h && summary[k].hue && hue_distance(*h, *summary[k].hue) > apart) {
        double nearest = apart;
        for (std::size_t j = 0; j < parts.size(); ++j) {
          if (j == k || !summary[j].hue) continue;
          const double d = hue_distance(*h, *summary[j].hue);
          if (d > nearest || summary[j].box.exteriorDistance(frame.points[i]) > reach) continue;
          nearest = d;
          home = j;
        }
      }
      settled[home].push_back(i);
    }
  }
  parts = std::move(settled);
}

}  // namespace scenekb::perception::detail
