// The relations of a single frame in terms of its segments, for scoring against ground truth
// that knows segments' points (the mOSD labels, the synthetic studies' boxes): the segments
// observed by a fresh world model, and each object the rule file made of a segment named by
// that segment's id.
#pragma once

#include <string>
#include <tuple>
#include <vector>

#include "scenekb/kb/world_model.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception {

/// A relation between segments, e.g. {"on", {2, 1}}: segment 2 is on segment 1.
struct SegmentRelation {
  std::string name;
  std::vector<int> segments;
  // Not `<=> = default`: clang-tidy 14 misreads it (modernize-use-nullptr).
  bool operator==(const SegmentRelation&) const = default;
  bool operator<(const SegmentRelation& other) const {
    return std::tie(name, segments) < std::tie(other.name, other.segments);
  }
};

/// Observes the camera pose, every segment and a tick at time `t` in `model` (which should be
/// fresh: objects it already knows take part too), and returns the relations that hold
/// between objects made from this frame's segments, sorted. An object stands for the
/// segment it was made from (the rule file copies the segment's box into its pose).
/// @throws kb::RuleFileError, engine::EngineError as WorldModel::observe does.
std::vector<SegmentRelation> relate_segments(const Segmentation& segmentation,
                                             kb::WorldModel& model, double t = 0);

}  // namespace scenekb::perception
