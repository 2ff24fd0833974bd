#include "distinct_templates.h"

#include <algorithm>
#include <tuple>

namespace scenekb::perception::detail {

bool DistinctTemplates::insert(const std::vector<cv::linemod::Template>& parts) {
  // Each part as its size, level and feature count, then its features in a fixed order:
  // the count keeps one part's features from reading as the next part's header.
  std::vector<int> key;
  for (const cv::linemod::Template& part : parts) {
    std::vector<cv::linemod::Feature> features = part.features;
    std::sort(features.begin(), features.end(), [](const auto& a, const auto& b) {
      return std::tie(a.x, a.y, a.label) < std::tie(b.x, b.y, b.label);
    });
    key.insert(key.end(),
               {part.width, part.height, part.pyramid_level, static_cast<int>(features.size())});
    for (const cv::linemod::Feature& f : features) key.insert(key.end(), {f.x, f.y, f.label});
  }
  return seen_.insert(std::move(key)).second;
}

}  // namespace scenekb::perception::detail
