// Segments named by their shape and colour: a source of recognitions for the blocks that
// LINE-MOD&HS leaves unnamed.
//
// LINE-MOD matches a block's silhouette and gradients. A block that touches another, or
// stands behind one, shows a silhouette no template has, and goes unrecognised; the world
// model then holds it as an `unknown` object, of no type, colour or size. Its segment,
// though, is usually right: segmentation parts touching blocks of different hues, and
// completes a box the camera sees only the top of down to what holds it up
// (SegmenterOptions::complete_hidden_bottoms). This source compares each segment with the
// models of a model file, by:
// - its box: the height within `height_tolerance_m` of the model's, the footprint's short
//   side within `footprint_tolerance_m`, the long side within twice that (a box on
//   touching blocks takes in a sliver of its neighbour along the row). The height is the
//   sharper measure: the table and a block's top face bound it, where noise at the
//   silhouette widens the footprint;
// - its footprint's fill: the area of the convex hull of its points over its rectangle's,
//   within `fill_tolerance` of the model's (a cylinder's disc fills pi/4 of its square, a
//   cube's face all of it);
// - its mean hue within `hue_tolerance_deg` of the model's colour, where both have a hue,
//   and neither hued where one is not.
// The model that fits best is reported when it fits within every tolerance and no model of
// other attributes fits nearly as well; else nothing is. The recognition's similarity says
// how well: 1 for a perfect fit, `similarity_floor` at the edge of the tolerances.
//
// By default it names only the segments that the recognitions of `unless_recognized_by`
// (LINE-MOD&HS) leave out: where the two disagree, the paper's source is the one believed.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "scenekb/engine/option_problems.h"
#include "scenekb/kb/observations.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/linemod_source.h"
#include "scenekb/perception/source.h"

namespace scenekb::perception {

struct SegmentClassifierOptions {
  double height_tolerance_m = 0.006;
  double footprint_tolerance_m = 0.008;
  double fill_tolerance = 0.1;
  double hue_tolerance_deg = 25;
  /// A colour with less saturation (0..1) has no hue (grey, white, black).
  double min_saturation = 0.25;
  /// A model of other attributes (type, colour, size) that fits within the tolerances and
  /// within this much of the best (both as fractions of the tolerances, 0..1) makes the
  /// segment ambiguous: nothing is reported for it.
  double ambiguity = 0.25;
  /// Segments of fewer points are not classified.
  long min_points = 200;
  /// The similarity at the edge of the tolerances (0..1). At the default, the rules'
  /// `min_similarity` of rules/tabletop.yaml (0.95), every segment classified counts.
  double similarity_floor = 0.95;
  /// The source whose detections (FrameContext::detections) explain a segment, which is
  /// then not classified: one with a detection's centre in its box (grown by
  /// `explained_margin_m`). Empty, or on a frame where that source did not run (sources at
  /// their own rates), every segment is classified.
  std::string unless_recognized_by = std::string(LinemodSource::kHsName);
  double explained_margin_m = 0.01;

  bool operator==(const SegmentClassifierOptions&) const = default;
  /// Every option out of range, by name.
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// What the classifier compares of a model or a segment: its box (the footprint's sides,
/// longer first, and its height), the fill of its footprint (the convex hull's area over
/// the rectangle's) and its colour.
struct BlockShape {
  Eigen::Vector2d footprint = Eigen::Vector2d::Zero();
  double height = 0;
  double fill = 1;
  Eigen::Vector3d hsv = Eigen::Vector3d::Zero();  // hue in degrees, saturation and value 0..1
};
/// Of a model: its extents, the convex hull of its mesh's vertices seen from above, and the
/// mean colour of its vertices (or its `rgb` when they have none).
[[nodiscard]] BlockShape model_shape(const ObjectModel& model);

/// How far a segment is from a model, as a fraction of the tolerances: the largest of its
/// measures' misfits (1 at the edge of a tolerance); infinite when one has a hue and the
/// other has none.
[[nodiscard]] double misfit(const BlockShape& segment, const BlockShape& model,
                            const SegmentClassifierOptions& options);

struct SegmentClass {
  std::size_t model = 0;  // index into the models
  double misfit = 0;      // 0..1
};
/// The model the segment is, if one fits unambiguously. `models[k]` is model_shape of
/// `objects[k]`, whose attributes say which models are alike.
[[nodiscard]] std::optional<SegmentClass> classify(const BlockShape& segment,
                                                   const std::vector<BlockShape>& models,
                                                   const std::vector<ObjectModel>& objects,
                                                   const SegmentClassifierOptions& options);

class SegmentClassifier : public Source {
 public:
  static constexpr std::string_view kName = "segment_classifier";

  /// @throws engine::InvalidOptions for options with a problem; std::invalid_argument for
  /// no models.
  explicit SegmentClassifier(std::vector<ObjectModel> models, SegmentClassifierOptions options = {},
                             std::string name = std::string(kName));

  [[nodiscard]] std::string name() const override { return name_; }
  /// Recognitions of the segments a source before it found in this frame; none when no
  /// source segmented it (and so no table was fitted).
  std::vector<kb::Observation> observe(FrameContext& context) override;

 private:
  std::vector<ObjectModel> models_;
  std::vector<BlockShape> shapes_;
  SegmentClassifierOptions options_;
  std::string name_;
};

}  // namespace scenekb::perception
