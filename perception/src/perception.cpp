#include "scenekb/perception/perception.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace scenekb::perception {

namespace {

// A segment of the fitted table's frame, in the world frame of `world_from_table`.
kb::Segment in_world(const kb::Segment& segment, const Eigen::Isometry3d& world_from_table) {
  kb::Segment s = segment;
  s.centroid = world_from_table * segment.centroid;
  s.orientation = Eigen::Quaterniond(world_from_table.linear() *
                                     segment.orientation.normalized().toRotationMatrix())
                      .normalized();
  return s;
}

void check(const SourceSchedule& s, const char* name) {
  if (!(s.period_s >= 0))
    throw std::invalid_argument(std::string("Perception: the ") + name +
                                " period must be >= 0 seconds");
  if (!(s.start_after_s >= 0))
    throw std::invalid_argument(std::string("Perception: the ") + name +
                                " start must be >= 0 seconds");
}

// The rectangle of the segments' pixels, grown by `margin` on each side; empty for none.
ImageRegion around(const std::vector<FoundSegment>& segments, int width, int margin) {
  int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = -1, y1 = -1;
  for (const FoundSegment& s : segments)
    for (int i : s.indices) {
      x0 = std::min(x0, i % width);
      x1 = std::max(x1, i % width);
      y0 = std::min(y0, i / width);
      y1 = std::max(y1, i / width);
    }
  if (x1 < 0) return {};
  return {x0 - margin, y0 - margin, x1 - x0 + 1 + 2 * margin, y1 - y0 + 1 + 2 * margin};
}

// Whether the source runs at `t`, the runner's first frame having been at `first`. Its last
// run is recorded by the caller once the work is done, so that a frame whose processing
// throws leaves the source due.
bool is_due(const SourceSchedule& schedule, const std::optional<double>& last_run, double first,
            double t) {
  if (!schedule.enabled) return false;
  // A period of 0.1 s must run at t = 0.3 after 0.2, which floating point may put a hair
  // short of 0.1 apart.
  constexpr double kSlack = 1e-9;
  if (!last_run) return t - first >= schedule.start_after_s - kSlack;
  return t - *last_run >= schedule.period_s - kSlack;
}

}  // namespace

Perception::Perception(PerceptionOptions options,
                       std::shared_ptr<const LinemodRecognizer> recognizer)
    : options_(std::move(options)), recognizer_(std::move(recognizer)) {
  check(options_.segmentation, "segmentation");
  check(options_.linemod, "linemod");
  check(options_.linemod_hs, "linemod_hs");
  if (!(options_.threshold >= 0 && options_.threshold <= 1))
    throw std::invalid_argument("Perception: the threshold must be within 0..1");
  if (options_.recognition_margin_px < 0 || options_.recognition_margin_px > 100000)
    throw std::invalid_argument("Perception: the recognition margin must be within 0..100000 px");
  if ((options_.linemod.enabled || options_.linemod_hs.enabled) && !recognizer_)
    throw std::invalid_argument(
        "Perception: a LINE-MOD source is enabled but there is no recognizer");
}

FrameResult Perception::process(const RgbdFrame& frame, const std::optional<kb::CameraPose>& camera,
                                double t) {
  if (!std::isfinite(t)) throw std::invalid_argument("Perception::process: the time is not finite");
  if (last_t_ && t < *last_t_)
    throw std::invalid_argument("Perception::process: time " + std::to_string(t) +
                                " is earlier than the last frame's, " + std::to_string(*last_t_));

  FrameResult result;
  const double first = first_t_.value_or(t);
  const bool segment_due = is_due(options_.segmentation, last_segmentation_, first, t);
  const bool linemod_due = is_due(options_.linemod, last_linemod_, first, t);
  const bool hs_due = is_due(options_.linemod_hs, last_linemod_hs_, first, t);
  // Called on the way out of a frame done: what ran, ran at `t`.
  auto done = [&](bool recognizers_ran) {
    first_t_ = first;
    last_t_ = t;
    if (segment_due) last_segmentation_ = t;
    if (recognizers_ran && linemod_due) last_linemod_ = t;
    if (recognizers_ran && hs_due) last_linemod_hs_ = t;
    result.segmented = segment_due;
  };
  if (!segment_due && !linemod_due && !hs_due) {
    done(false);
    return result;
  }

  // The world frame: the caller's, or the table's. Where the recognizers search: around
  // this frame's segments, from the quick segmentation when the full one is not due.
  std::optional<Segmentation> segmentation;
  const bool recognize = linemod_due || hs_due;
  if (segment_due) {
    segmentation = segment_tabletop(frame, options_.segmenter);
    result.table = segmentation->table;
  } else if (recognize && options_.recognize_around_segments) {
    SegmenterOptions quick = options_.segmenter;
    quick.clustering = Clustering::euclidean;
    segmentation = segment_tabletop(frame, quick);
    result.table = segmentation->table;
  } else if (!camera) {
    result.table = fit_table(frame, options_.segmenter);  // the objects are not wanted
  }
  kb::CameraPose pose;
  if (camera) {
    pose = *camera;
  } else if (result.table) {
    pose = result.table->camera_pose;
  } else {
    // No world frame: the recognizers did not run, and stay due; the segmenter did (and found
    // no table).
    done(false);
    return result;
  }
  const Eigen::Isometry3d world_from_camera = pose.world_from_camera();

  result.observations.push_back({t, pose});
  if (recognize) {
    result.matched = true;
    std::vector<Detection> found =
        segmentation && result.table && options_.recognize_around_segments
            ? recognizer_->detect(
                  frame, options_.threshold,
                  around(segmentation->segments, frame.width, options_.recognition_margin_px))
            : recognizer_->detect(frame, options_.threshold);
    // The table the objects stand on, in the camera frame: fitted, or the world's z = 0.
    RefinementOptions refinement = options_.refinement;
    if (result.table) {
      refinement.support_plane = result.table->plane;
    } else {
      const Eigen::Vector3d up = world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d origin = world_from_camera.inverse().translation();
      refinement.support_plane = Eigen::Vector4d(up.x(), up.y(), up.z(), -up.dot(origin));
    }
    auto refine = [&](std::vector<Detection>& detections) {
      if (!options_.refine_poses) return;
      for (Detection& d : detections) {
        const RefinedPose r =
            refine_pose(frame, *recognizer_->model(d.model).mesh, d.camera_from_model, refinement);
        if (r.converged) d.camera_from_model = r.camera_from_model;
      }
    };
    // Refining costs more than the HS test, which needs only the image box: when only
    // LINE-MOD&HS is due, only what it accepts is refined.
    if (linemod_due) refine(found);
    if (hs_due) {
      result.linemod_hs = recognizer_->accept_by_hs(frame, found);
      if (!linemod_due) refine(result.linemod_hs);
    }
    if (linemod_due) result.linemod = std::move(found);
    for (const Detection& d : result.linemod)
      result.observations.push_back({t, recognizer_->to_recognition(d, pose, "linemod")});
    for (const Detection& d : result.linemod_hs)
      result.observations.push_back({t, recognizer_->to_recognition(d, pose, "linemod_hs")});
  }
  if (segment_due && segmentation->table) {
    const Eigen::Isometry3d world_from_table =
        world_from_camera * segmentation->table->table_from_camera.inverse();
    for (const FoundSegment& s : segmentation->segments)
      result.observations.push_back({t, in_world(s.segment, world_from_table)});
    result.segments = std::move(segmentation->segments);
  }
  result.observations.push_back({t, kb::Tick{}});
  done(true);
  return result;
}

}  // namespace scenekb::perception
