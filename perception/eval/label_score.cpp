#include "eval/label_score.h"

#include <map>
#include <stdexcept>
#include <string>

namespace scenekb::perception {

namespace {

constexpr std::uint32_t kObjectLabelBase = 10;

bool is_table(std::uint32_t label) { return label >= 1 && label < kObjectLabelBase; }
int object_of(std::uint32_t label) { return static_cast<int>(label / kObjectLabelBase); }

double share(long part, long whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

}  // namespace

SegmentationScore score_segmentation(const Segmentation& segmentation, const RgbdFrame& frame,
                                     const std::vector<std::uint32_t>& labels,
                                     const MatchCriteria& criteria) {
  if (labels.size() != frame.points.size())
    throw std::invalid_argument("score_segmentation: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(frame.points.size()) + " points");
  SegmentationScore score;
  std::vector<char> in_table(frame.points.size(), 0);
  if (segmentation.table)
    for (int i : segmentation.table->inliers) in_table[i] = 1;
  std::map<int, long> object_points;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    if (!frame.points[i].allFinite()) continue;
    const bool truth = is_table(labels[i]);
    if (in_table[i] && truth) ++score.table_true;
    if (in_table[i] && !truth) ++score.table_false;
    if (!in_table[i] && truth) ++score.table_missed;
    if (object_of(labels[i]) >= 1) ++object_points[object_of(labels[i])];
  }
  score.table_precision = share(score.table_true, score.table_true + score.table_false);
  score.table_recall = share(score.table_true, score.table_true + score.table_missed);

  // overlap[segment id][object] = points of the object in the segment (0 = not an object).
  std::map<int, std::map<int, long>> overlap;
  std::map<int, long> segment_size;
  for (const FoundSegment& s : segmentation.segments) {
    segment_size[s.id] = static_cast<long>(s.indices.size());
    for (int i : s.indices) ++overlap[s.id][object_of(labels[i])];
  }
  for (const auto& [object, points] : object_points) {
    ObjectScore o;
    o.object = object;
    o.points = points;
    long best = 0;
    for (const auto& [id, by_object] : overlap) {
      auto it = by_object.find(object);
      if (it != by_object.end() && it->second > best) {
        best = it->second;
        o.best_segment = id;
      }
    }
    o.coverage = share(best, points);
    if (o.best_segment != 0) o.foreign = 1.0 - share(best, segment_size[o.best_segment]);
    o.found = o.coverage >= criteria.min_coverage && o.foreign <= criteria.max_foreign;
    if (o.found) ++score.found;
    if (o.coverage < criteria.min_coverage) ++score.split_objects;
    score.objects.push_back(o);
  }
  for (const auto& [id, by_object] : overlap) {
    int majority_of = 0;
    for (const auto& [object, points] : by_object)
      if (object >= 1 && share(points, object_points[object]) >= criteria.min_coverage)
        ++majority_of;
    if (majority_of >= 2) ++score.merged_segments;
  }
  return score;
}

}  // namespace scenekb::perception
