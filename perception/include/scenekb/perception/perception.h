// The perception runner: one camera frame (colour, depth, camera pose, time) in, the world
// model's observations out, from every source that is enabled and due. Sources run at their
// own rates, as on the paper's robot, where segmentation is cheap and LINE-MOD is not: a
// source with a period runs on the first frame at least that long after its last run, and
// sources can take turns, so that on one core no frame pays for all of them.
//
//     perception::Perception perception(options, recognizer);
//     for (each frame)
//       model.observe(perception.process(frame, head_pose, t).observations);
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "scenekb/kb/observations.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/pose_refinement.h"
#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception {

struct SourceSchedule {
  bool enabled = true;
  double period_s = 0;  // 0: every frame
  /// How long after the runner's first frame (the first it finished) the source first
  /// runs; 0: on that frame. Two sources of one period, started half a period apart, take
  /// turns (segmentation on even frames, LINE-MOD on odd ones).
  double start_after_s = 0;
};

struct PerceptionOptions {
  SourceSchedule segmentation;
  /// Plain LINE-MOD (colour unknown) and LINE-MOD&HS. When both are due on a frame, the
  /// matching runs once and the histogram test filters its detections.
  SourceSchedule linemod{false, 0};
  SourceSchedule linemod_hs;
  double threshold = 0.95;  // LINE-MOD's similarity, 0..1 (the paper's default)
  /// LINE-MOD searches only around the frame's segments: the rectangle of their pixels,
  /// grown by `recognition_margin_px` on each side (and then to LINE-MOD's sizes,
  /// linemod.h). What stands on the table is among the segments, and the rest of the image
  /// costs time: a frame with no segment is not searched. On a frame where segmentation is
  /// not due, the segments come from a quick segmentation (`Clustering::euclidean`, its
  /// segments not reported): it costs a few milliseconds, and touching objects merging
  /// there does not matter to a search region. With this off, or where no table is found on
  /// a frame with a camera pose, the whole image is searched (without a camera pose, no
  /// table means no world frame: process() says what happens then).
  bool recognize_around_segments = true;
  int recognition_margin_px = 16;
  /// Each detection's template pose refined with ICP against the depth; a detection whose
  /// refinement does not converge keeps its template pose.
  bool refine_poses = true;
  SegmenterOptions segmenter;
  RefinementOptions refinement;
};

struct FrameResult {
  /// In the order the world model takes them: the camera pose, the recognitions, the
  /// segments, then a tick. Empty when no source was due (a tick would lower the confidence
  /// of objects that no source looked for) or when no world frame could be found.
  std::vector<kb::Observation> observations;
  bool segmented = false, matched = false;  // which sources ran
  /// What they found, in the camera frame, for drawing and debugging.
  std::optional<Table> table;
  std::vector<FoundSegment> segments;
  std::vector<Detection> linemod, linemod_hs;
};

class Perception {
 public:
  /// Recognition needs a recognizer; without one, the LINE-MOD sources must be disabled.
  /// @throws std::invalid_argument for a negative period or start, a threshold outside 0..1, a
  /// recognition margin outside 0..100000 pixels, or an enabled LINE-MOD source without a
  /// recognizer.
  explicit Perception(PerceptionOptions options,
                      std::shared_ptr<const LinemodRecognizer> recognizer = nullptr);

  /// The observations of `frame`, taken at time `t` (seconds, never decreasing) from
  /// `camera`, in the world frame. Without a camera pose the world frame is the table's
  /// that segmentation fits (segmentation.h): the table is then fitted on every frame where
  /// a source is due (when segmentation is not due, by the quick segmentation that bounds
  /// LINE-MOD's search, or by fit_table() alone: each costs a few milliseconds of the full
  /// segmentation's tens), and a frame where no table is found gives no observations:
  /// the segmenter has run (`segmented`, if it was due), the recognizers have not, and stay
  /// due. A source's run counts only once the frame is done: when processing throws, every
  /// source that was due stays due, and the frame does not count as the last one (nor as
  /// the first, from which `start_after_s` counts).
  /// @throws std::invalid_argument for a time earlier than the last frame processed without
  /// an error, or what the segmenter throws for a malformed frame.
  FrameResult process(const RgbdFrame& frame, const std::optional<kb::CameraPose>& camera,
                      double t);

  [[nodiscard]] const PerceptionOptions& options() const { return options_; }

 private:
  PerceptionOptions options_;
  std::shared_ptr<const LinemodRecognizer> recognizer_;
  std::optional<double> first_t_, last_t_, last_segmentation_, last_linemod_, last_linemod_hs_;
};

}  // namespace scenekb::perception
