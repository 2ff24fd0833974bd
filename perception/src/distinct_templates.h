// Telling a LINE-MOD template from the ones a class already has, feature for feature.
// Internal to perception/ (OpenCV types).
#pragma once

#include <set>
#include <vector>

#include <opencv2/rgbd/linemod.hpp>

namespace scenekb::perception::detail {

/// The templates seen so far, as their parts' sizes, pyramid levels and features. Two
/// templates are the same when each part has the same size and level and the same
/// features (position and label), in any order: OpenCV's similarity is a sum over the
/// features, so the two score every place of every image alike, and the second adds a
/// match only where the first has one as good, of the same box. A symmetric block gives
/// such views (a cube from behind can be a cube from the front), and each costs the
/// matching its time.
class DistinctTemplates {
 public:
  /// True when `parts` (a template's parts, one per modality and pyramid level) is unlike
  /// every template given before; it is then remembered.
  bool insert(const std::vector<cv::linemod::Template>& parts);

 private:
  std::set<std::vector<int>> seen_;
};

}  // namespace scenekb::perception::detail
