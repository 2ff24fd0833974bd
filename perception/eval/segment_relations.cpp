#include "eval/segment_relations.h"

#include <algorithm>
#include <map>

namespace scenekb::perception {

namespace {

// The segment whose box centre is where the object is: the rule file creates an unknown
// object with its segment's centroid as its pose, so the match is exact up to the text
// round trip of numbers (none: terms keep doubles).
int segment_at(const Segmentation& segmentation, const Eigen::Vector3d& position) {
  int best = 0;
  double best_distance = 1e-6;
  for (const FoundSegment& s : segmentation.segments) {
    const double d = (s.segment.centroid - position).norm();
    if (d < best_distance) {
      best_distance = d;
      best = s.id;
    }
  }
  return best;
}

}  // namespace

std::vector<SegmentRelation> relate_segments(const Segmentation& segmentation,
                                             kb::WorldModel& model, double t) {
  std::vector<SegmentRelation> out;
  if (!segmentation.table) return out;
  std::vector<kb::Observation> frame;
  frame.push_back({t, segmentation.table->camera_pose});
  for (const FoundSegment& s : segmentation.segments) frame.push_back({t, s.segment});
  frame.push_back({t, kb::Tick{}});
  model.observe(frame);

  std::map<std::string, int> segment_of;
  for (const kb::ObjectState& o : model.objects()) {
    const int id = segment_at(segmentation, o.position);
    if (id != 0) segment_of[o.id] = id;
  }
  for (const kb::Relation& r : model.relations()) {
    SegmentRelation relation{r.name, {}};
    bool all_known = true;
    for (const engine::Constant& a : r.args) {
      auto it = a.is_symbol() ? segment_of.find(a.symbol_name()) : segment_of.end();
      if (it == segment_of.end()) {
        all_known = false;
        break;
      }
      relation.segments.push_back(it->second);
    }
    if (all_known) out.push_back(std::move(relation));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace scenekb::perception
