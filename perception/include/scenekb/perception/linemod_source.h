// LINE-MOD as a source of the perception runner (source.h): the recognizer's matches in a
// frame, their poses refined against the depth, reported as recognitions in the world frame.
// Plain LINE-MOD matches shapes and cannot tell colours (its recognitions' colour is
// `unknown`); LINE-MOD&HS keeps only the matches whose hue-saturation histogram agrees with
// the model's, and names the model's colour.
//
//     auto recognizer = std::make_shared<const perception::LinemodRecognizer>(models);
//     perception.add(std::make_unique<perception::LinemodSource>(recognizer), {.period_s = 0.1});
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "scenekb/perception/linemod.h"
#include "scenekb/perception/pose_refinement.h"
#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/source.h"

namespace scenekb::perception {

struct LinemodSourceOptions {
  /// LINE-MOD&HS (the histogram test, colours named) or plain LINE-MOD (colour unknown).
  bool hs_test = true;
  double threshold = 0.95;  // LINE-MOD's similarity, 0..1 (the paper's default)
  /// LINE-MOD searches only around the frame's segments: the rectangle of their pixels,
  /// grown by `recognition_margin_px` on each side (and then to LINE-MOD's sizes,
  /// linemod.h). What stands on the table is among the segments, and the rest of the image
  /// costs time: a frame with no segment is not searched. The segments are those a source
  /// before this one found in the frame; when none segmented it, a quick segmentation
  /// (`quick_segmenter`, its segments not reported): it costs a few milliseconds, and
  /// touching objects merging there does not matter to a search region. With this off, or
  /// where the frame has no table, the whole image is searched.
  bool recognize_around_segments = true;
  int recognition_margin_px = 16;
  SegmenterOptions quick_segmenter = [] {
    SegmenterOptions o;
    o.clustering = Clustering::kEuclidean;
    return o;
  }();
  /// Each detection's template pose refined with ICP against the depth; a detection whose
  /// refinement does not converge keeps its template pose. The plane the objects stand on is
  /// the frame's table when one was fitted this frame, else the world's z = 0.
  bool refine_poses = true;
  RefinementOptions refinement;
  /// A recognition's orientation turned, by the least rotation, to stand the model's axis
  /// nearest the world's z along it: a block rests on one of its faces, and a pose tilted
  /// by a template's view or the refinement (29 degrees, seen on a stack) puts its bottom
  /// below the top it rests on, so `on` fails. Off for objects that lean. Only the
  /// reported recognition is turned, after the segment gate: the detections left for the
  /// sources after it (FrameContext::detections) keep LINE-MOD's pose.
  bool upright = true;
  /// LINE-MOD&HS only: a recognition stands only where a segment of the frame agrees with
  /// it: its (refined) centre inside a segment's box grown by `segment_margin` metres; the
  /// model's footprint no wider than the segment's by more than the margin, and the
  /// segment no taller than the model by more (a small cube's match on a large one's top;
  /// a segment may be shorter than its model, the object's foot hidden behind another); on a
  /// segment no wider than the model, the centre within twice the margin of the segment's;
  /// the model's footprint, at the detection's pose, and the segment's sharing at least
  /// `segment_overlap` of the smaller one's area (kb::footprint_overlap); and the segment's
  /// mean hue within `segment_hue_deg` of the model's colour (where both have a hue:
  /// saturation of 0.25 and more). On touching blocks a match straddles two,
  /// or a large block's template covers two small ones, and its histogram can agree with a
  /// neighbour's colour; the segments, which part touching blocks of different hues, do
  /// not. Needs the segments of a source before this one;
  /// without them nothing is dropped.
  bool segment_gate = true;
  double segment_margin = 0.01;
  double segment_hue_deg = 30;
  double segment_overlap = 0.8;

  bool operator==(const LinemodSourceOptions&) const = default;
  /// Every option out of range, by name: the threshold outside 0..1, a margin outside
  /// 0..100000 px, a segment margin outside 0..1 m or a hue outside 0..180 degrees, the quick
  /// segmenter's or the refinement's (engine/option_problems.h).
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// The orientation turned by the least rotation that puts the model's axis nearest the
/// world's z (up) along it: the pose of a body resting on one of its faces.
[[nodiscard]] Eigen::Quaterniond standing_upright(const Eigen::Quaterniond& world_from_model);

class LinemodSource : public Source {
 public:
  /// The names the runner gives the two kinds by default (Perception(PerceptionOptions)).
  static constexpr std::string_view kPlainName = "linemod";
  static constexpr std::string_view kHsName = "linemod_hs";

  /// `name` empty: kHsName or kPlainName, as options.hs_test says. Two LINE-MOD sources of
  /// one recognizer whose options differ only in `hs_test` match once a frame: the later
  /// one takes the earlier one's matches (LINE-MOD&HS then filters plain LINE-MOD's).
  /// @throws std::invalid_argument for no recognizer or options with a problem().
  explicit LinemodSource(std::shared_ptr<const LinemodRecognizer> recognizer,
                         LinemodSourceOptions options = {}, std::string name = {});

  [[nodiscard]] std::string name() const override { return name_; }
  /// One recognition per detection, in the order of the detections it reports
  /// (FrameContext::add_detections under its name, and so FrameResult::detections).
  std::vector<kb::Observation> observe(FrameContext& context) override;

  [[nodiscard]] const LinemodSourceOptions& options() const { return options_; }
  [[nodiscard]] const std::shared_ptr<const LinemodRecognizer>& recognizer() const {
    return recognizer_;
  }

 private:
  std::shared_ptr<const LinemodRecognizer> recognizer_;
  LinemodSourceOptions options_;
  std::string name_;
};

/// The detection as the world model's observation, in the world frame of `camera`: the
/// model's type, size and shape, and its colour if `color_known` (else `unknown`).
kb::Recognition to_recognition(const LinemodRecognizer& recognizer, const Detection& detection,
                               const kb::CameraPose& camera, std::string source, bool color_known);

}  // namespace scenekb::perception
