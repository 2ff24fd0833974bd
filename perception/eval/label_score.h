// Scoring a segmentation against per-point ground-truth labels, as the mOSD captures have
// them: label 0 is invalid, 1-9 the table, and label / 10 = k >= 1 names object k (31, 41, ...
// mark pieces of one object split by occlusion, so they count as that object).
#pragma once

#include <cstdint>
#include <vector>

#include "scenekb/perception/segmentation.h"

namespace scenekb::perception {

struct MatchCriteria {
  /// An object is found when one segment holds at least this share of its points...
  double min_coverage = 0.5;
  /// ... and at most this share of that segment's points belong to something else.
  double max_foreign = 0.2;
};

struct ObjectScore {
  int object = 0;        // k
  long points = 0;       // its labelled points with depth
  int best_segment = 0;  // the id of the segment holding most of them, 0 if none
  double coverage = 0;   // share of the object's points in that segment
  double foreign = 0;    // share of that segment's points not of this object
  bool found = false;
};

struct SegmentationScore {
  // Table plane inliers against the table labels (1-9), over points with depth.
  long table_true = 0, table_false = 0, table_missed = 0;
  double table_precision = 0, table_recall = 0;
  std::vector<ObjectScore> objects;  // by object number
  int found = 0;
  /// Segments holding most of the points of two or more objects: touching objects merged.
  int merged_segments = 0;
  /// Objects whose points are spread so that no segment holds min_coverage of them.
  int split_objects = 0;
};

/// @throws std::invalid_argument if `labels` is not one per point of the segmented frame.
SegmentationScore score_segmentation(const Segmentation& segmentation, const RgbdFrame& frame,
                                     const std::vector<std::uint32_t>& labels,
                                     const MatchCriteria& criteria = {});

}  // namespace scenekb::perception
