// The perception runner: one camera frame (colour, depth, camera pose, time) in, the world
// model's observations out, from an ordered list of sources (source.h), each run when it is
// due. Sources run at their own rates, as on the paper's robot, where segmentation is cheap
// and LINE-MOD is not: a source with a period runs on the first frame at least that long
// after its last run, and sources can take turns, so that on one core no frame pays for all
// of them.
//
//     perception::Perception perception(options, recognizer);  // segmentation, LINE-MOD&HS
//     perception.add(std::make_unique<MarkerSource>(), {.period_s = 0.2});  // one of yours
//     for (each frame)
//       model.observe(perception.process(frame, head_pose, t).observations);
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scenekb/engine/option_problems.h"
#include "scenekb/kb/observations.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/linemod_source.h"
#include "scenekb/perception/pose_refinement.h"
#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segment_classifier.h"
#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/source.h"

namespace scenekb::perception {

struct SourceSchedule {
  bool enabled = true;
  double period_s = 0;  // 0: every frame
  /// How long after the runner's first frame (the first it finished) the source first
  /// runs; 0: on that frame. Two sources of one period, started half a period apart, take
  /// turns (segmentation on even frames, LINE-MOD on odd ones).
  double start_after_s = 0;

  /// A period or start that is negative or not a number, by name.
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// The standard sources: segmentation, plain LINE-MOD, LINE-MOD&HS and the segment
/// classifier, in that order (so that LINE-MOD searches around the segments, and the
/// classifier names the segments LINE-MOD&HS left unnamed). Perception(PerceptionOptions)
/// adds those enabled; add() appends more.
struct PerceptionOptions {
  SourceSchedule segmentation;
  /// Plain LINE-MOD (colour unknown) and LINE-MOD&HS. When both are due on a frame, the
  /// matching runs once and the histogram test filters its detections.
  SourceSchedule linemod{false, 0};
  SourceSchedule linemod_hs;
  /// For both LINE-MOD sources (LinemodSourceOptions says what each does).
  double threshold = 0.95;
  bool recognize_around_segments = true;
  int recognition_margin_px = 16;
  bool refine_poses = true;
  /// LINE-MOD&HS keeps only recognitions a segment of the frame agrees with (position,
  /// size, hue: LinemodSourceOptions::segment_gate).
  bool segment_gate = true;
  /// Recognitions stood on the face nearest the table (LinemodSourceOptions::upright).
  bool upright = true;
  /// Segments named by their box, footprint and hue against the recognizer's models
  /// (segment_classifier.h): on by default, after LINE-MOD&HS, for the segments it left
  /// unnamed. Needs a recognizer, for its models.
  SourceSchedule segment_classifier;
  SegmentClassifierOptions classifier;
  /// The segmentation's, the table's (the runner's: see Perception), and, with Euclidean
  /// clusters, the quick segmentation's that bounds LINE-MOD's search.
  SegmenterOptions segmenter;
  RefinementOptions refinement;

  /// The options of the LINE-MOD source of either kind.
  [[nodiscard]] LinemodSourceOptions linemod_source(bool hs_test) const;
  /// Every option out of range, by name ("linemod_hs.period_s", "segmenter.min_points").
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// What a frame gave.
struct FrameResult {
  /// In the order the world model takes them: the camera pose, the recognitions, the
  /// segments, then a tick (of each kind, by source in the runner's order and, within a
  /// source, in its order). Empty when no source was due (a tick would lower the confidence
  /// of objects that no source looked for) or when no world frame could be found.
  std::vector<kb::Observation> observations;
  /// The names of the sources that ran, in the order they ran.
  std::vector<std::string> ran;
  /// What they found, in the camera frame, for drawing and debugging: the table (when it
  /// was fitted on this frame), the segments sources reported, and each source's
  /// detections by its name (a LINE-MOD source's in the order of its recognitions).
  std::optional<Table> table;
  std::vector<FoundSegment> segments;
  std::map<std::string, std::vector<Detection>, std::less<>> detections;

  [[nodiscard]] bool did_run(std::string_view source) const;
  /// The detections of `source`, or none.
  [[nodiscard]] const std::vector<Detection>& detections_of(std::string_view source) const;
};

class Perception {
 public:
  /// A runner with no source: add them with add(). `table` gives the options of the table
  /// fit (its plane fields: voxel_size, plane_threshold, ransac_iterations), which every
  /// source of a frame shares. @throws engine::InvalidOptions for options with a problem.
  explicit Perception(const SegmenterOptions& table = {});
  /// The standard sources that `options` enables. Recognition needs a recognizer; without
  /// one, the LINE-MOD sources must be disabled.
  /// @throws engine::InvalidOptions (an std::invalid_argument) for options with a problem
  /// (PerceptionOptions::validate()); std::invalid_argument for an enabled LINE-MOD source
  /// or segment classifier without a recognizer.
  explicit Perception(const PerceptionOptions& options,
                      const std::shared_ptr<const LinemodRecognizer>& recognizer = nullptr);
  ~Perception();
  Perception(Perception&&) noexcept;
  Perception& operator=(Perception&&) noexcept;

  /// Appends a source, run after those added before it. A disabled schedule keeps it in
  /// the list without running it.
  /// @throws std::invalid_argument for no source, a name that is empty or already a
  /// source's, or a schedule with a problem (validate()).
  void add(std::unique_ptr<Source> source, SourceSchedule schedule = {});
  /// The sources' names, in the order they run.
  [[nodiscard]] std::vector<std::string> sources() const;

  /// The observations of `frame`, taken at time `t` (seconds, never decreasing) from
  /// `camera`, in the world frame. Without a camera pose the world frame is the table's
  /// that the runner fits (segmentation.h), on every frame where a source is due (it costs
  /// a few milliseconds of a full segmentation's tens, and every source of the frame
  /// shares it), and a frame where no table is found gives no observations and runs no
  /// source: they all stay due. A source's run counts only once the frame is done: when
  /// processing throws, every source that was due stays due, and the frame does not count
  /// as the last one (nor as the first, from which `start_after_s` counts).
  /// @throws std::invalid_argument for a time that is not finite or earlier than the last
  /// frame processed without an error, or a frame with a frame_problem(); what a source
  /// throws; std::logic_error when called from a source (so is add()), or for a source that
  /// reports what is not its own: a camera pose or a tick, another time, another source's
  /// name, or an observation the world model cannot take (kb::observation_problem).
  FrameResult process(const RgbdFrame& frame, const std::optional<kb::CameraPose>& camera,
                      double t);

 private:
  struct Scheduled {
    std::unique_ptr<Source> source;
    std::string name;
    SourceSchedule schedule;
    std::optional<double> last_run;
  };
  SegmenterOptions table_options_;
  std::vector<Scheduled> sources_;
  std::optional<double> first_t_, last_t_;
  bool processing_ = false;  // a source may not call back into process() or add()
};

}  // namespace scenekb::perception
