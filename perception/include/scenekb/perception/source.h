// A source of observations for the perception runner (perception.h): a detector that turns
// one camera frame into the world model's observations, such as depth segmentation, LINE-MOD,
// or a user's colour-blob finder or fiducial reader. The runner calls each source that is due,
// in the order they were added, with a FrameContext: the frame, the camera in the world frame,
// the table, and what the sources before it found in this frame, so that one source's work
// can bound another's (LINE-MOD searches around the segments segmentation found).
//
//     class BlobSource : public perception::Source {
//      public:
//       std::string name() const override { return "blobs"; }
//       std::vector<kb::Observation> observe(perception::FrameContext& frame) override {
//         ...  // find blobs in frame.frame(), place them with frame.world_from_camera()
//       }
//     };
//     perception.add(std::make_unique<BlobSource>(), {.period_s = 0.1});
//
// Nothing in kb/ knows a source: a recognition carries its source's name, and the rule file
// decides what a source's word is worth.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/kb/observations.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception {

class Perception;

namespace detail {
struct FrameContextAccess;
}

/// One frame as the sources see it while the runner processes it.
class FrameContext {
 public:
  /// `table_options` are the plane fields of SegmenterOptions (voxel_size, plane_threshold,
  /// ransac_iterations) used by table(). The frame must outlive the context.
  FrameContext(const RgbdFrame& frame, double t, const SegmenterOptions& table_options);
  ~FrameContext();
  FrameContext(const FrameContext&) = delete;
  FrameContext& operator=(const FrameContext&) = delete;

  [[nodiscard]] const RgbdFrame& frame() const;
  [[nodiscard]] double time() const;

  /// The camera in the world frame: the pose the runner was given, or, without one, the
  /// fitted table's (the world frame is then the table's, segmentation.h). Set before any
  /// source runs.
  [[nodiscard]] const kb::CameraPose& camera() const;
  [[nodiscard]] const Eigen::Isometry3d& world_from_camera() const;

  /// The table the objects stand on, in the camera frame: fitted (RANSAC, a few
  /// milliseconds) on the first call of the frame and kept for the others. None if the frame
  /// has no table plane.
  const std::optional<Table>& table();
  /// The table if it was fitted this frame already, else nullptr: for a source that uses
  /// the table when it is at hand and would not pay for fitting it.
  [[nodiscard]] const std::optional<Table>* fitted_table() const;

  /// The segments a source before this one found in this frame (their ids as it gave them),
  /// or nullptr if none segmented it.
  [[nodiscard]] const std::vector<FoundSegment>* segments() const;
  /// The detections (image boxes and camera-frame poses) a source before this one reported
  /// under its name, or nullptr.
  [[nodiscard]] const std::vector<Detection>* detections(std::string_view source) const;

  /// For sources: what they found, for the sources after them and for FrameResult. Segments
  /// from several sources are kept in the order reported.
  void add_segments(std::vector<FoundSegment> segments);
  void add_detections(std::string_view source, std::vector<Detection> detections);

 private:
  friend class Perception;
  friend struct detail::FrameContextAccess;
  void set_camera(const kb::CameraPose& camera);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A detector the runner schedules. Implementations need not be thread-safe: the runner
/// calls one source at a time.
class Source {
 public:
  virtual ~Source() = default;
  /// The source's name: unique among a runner's sources. A recognition it reports carries it
  /// as its `source`, and FrameResult keys its detections by it.
  [[nodiscard]] virtual std::string name() const = 0;
  /// What the source observes in this frame, in the world frame of `context.camera()`:
  /// recognitions and segments (a source reports no camera pose and no tick: the runner
  /// does). It may throw for a frame it cannot use; the runner then leaves every source
  /// that was due on this frame due on the next.
  virtual std::vector<kb::Observation> observe(FrameContext& context) = 0;
};

}  // namespace scenekb::perception
