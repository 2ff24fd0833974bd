#include "scenekb/perception/linemod_source.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "footprint_sides.h"
#include "frame_context.h"
#include "hue.h"
#include "scenekb/kb/geometry.h"
#include "segment_objects.h"

namespace scenekb::perception {

namespace {

using detail::Hsv;
using detail::hsv_of;
using detail::hue_distance;
using detail::kLeastHuedSaturation;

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

// Options that match alike: all but what filters the matches afterwards (the HS test and
// the segments' agreement).
bool match_alike(LinemodSourceOptions a, LinemodSourceOptions b) {
  a.hs_test = b.hs_test = false;
  a.segment_gate = b.segment_gate = false;
  a.segment_margin = b.segment_margin = 0;
  a.segment_hue_deg = b.segment_hue_deg = 0;
  a.segment_overlap = b.segment_overlap = 0;
  a.upright = b.upright = false;
  return a == b;
}

// Whether a segment of the frame agrees with the detection: the segment holds its centre
// (its box grown by the margin); the model's footprint is not wider than the segment's by
// more than the margin (a large cube's match over a small one's segment), nor the segment
// taller than the model by more (a small cube's match on a large one's top: LINE-MOD's
// edges of a small cube nearer the camera are a large one's farther away); a segment
// no wider than the model has the model centred on it (within twice the margin: a match
// straddling two touching blocks is not); the model's footprint, where the detection puts
// it, mostly over the segment's (a segment that took in a sliver of its neighbour is wider
// than its block, and a match on the neighbour has its centre in it); and the segment's
// hue does not contradict the model's colour.
bool segment_agrees(const Detection& d, const ObjectModel& model,
                    const std::vector<FoundSegment>& segments, const Table& table,
                    const LinemodSourceOptions& o) {
  const Eigen::Isometry3d table_from_model = table.table_from_camera * d.camera_from_model;
  const Eigen::Vector3d centre = table_from_model.translation();
  const Eigen::Quaterniond model_orientation(table_from_model.linear());
  const Hsv model_hsv = hsv_of(model.rgb[0], model.rgb[1], model.rgb[2]);
  const Eigen::Vector2d model_footprint = detail::footprint_sides(model.extents);
  // The model's extent along the table's normal, on the face the detection nearly stands it.
  Eigen::Index up = 0;
  table_from_model.linear().row(2).cwiseAbs().maxCoeff(&up);
  const double model_height = model.extents[up];
  for (const FoundSegment& f : segments) {
    const kb::Segment& s = f.segment;
    const Eigen::Vector3d local = s.orientation.normalized().conjugate() * (centre - s.centroid);
    if (((local.cwiseAbs() - s.extents / 2).array() > o.segment_margin).any()) continue;
    const Eigen::Vector2d segment_footprint = detail::footprint_sides(s.extents);
    if (((model_footprint - segment_footprint).array() > o.segment_margin).any()) continue;
    if (s.extents.z() - model_height > o.segment_margin) continue;
    const bool model_sized =
        ((segment_footprint - model_footprint).array() <= 2 * o.segment_margin).all();
    if (model_sized && local.head<2>().norm() > 2 * o.segment_margin) continue;
    const kb::OrientedBox model_box{centre, model_orientation, model.extents};
    if (kb::footprint_overlap(model_box, {s.centroid, s.orientation, s.extents}) <
        o.segment_overlap)
      continue;
    const bool both_hued =
        model_hsv.saturation >= kLeastHuedSaturation && s.hsv.y() >= kLeastHuedSaturation;
    if (!both_hued || hue_distance(model_hsv.hue, s.hsv.x()) <= o.segment_hue_deg) return true;
  }
  return false;
}

}  // namespace

Eigen::Quaterniond standing_upright(const Eigen::Quaterniond& world_from_model) {
  const Eigen::Matrix3d r = world_from_model.normalized().toRotationMatrix();
  Eigen::Index k = 0;
  r.row(2).cwiseAbs().maxCoeff(&k);
  const Eigen::Vector3d axis = r(2, k) < 0 ? Eigen::Vector3d(-r.col(k)) : Eigen::Vector3d(r.col(k));
  return (Eigen::Quaterniond::FromTwoVectors(axis, Eigen::Vector3d::UnitZ()) *
          Eigen::Quaterniond(r))
      .normalized();
}

engine::OptionProblems LinemodSourceOptions::validate() const {
  engine::OptionProblems p;
  if (!(threshold >= 0 && threshold <= 1)) p.push_back({"threshold", "must be within 0..1"});
  if (recognition_margin_px < 0 || recognition_margin_px > 100000)
    p.push_back({"recognition_margin_px", "must be within 0..100000"});
  if (!(segment_margin >= 0 && segment_margin <= 1))
    p.push_back({"segment_margin", "must be within 0..1 m"});
  if (!(segment_overlap >= 0 && segment_overlap <= 1))
    p.push_back({"segment_overlap", "must be within 0..1"});
  if (!(segment_hue_deg >= 0 && segment_hue_deg <= 180))
    p.push_back({"segment_hue_deg", "must be within 0..180 degrees"});
  engine::add_nested(p, "quick_segmenter", quick_segmenter.validate());
  engine::add_nested(p, "refinement", refinement.validate());
  return p;
}

LinemodSource::LinemodSource(std::shared_ptr<const LinemodRecognizer> recognizer,
                             LinemodSourceOptions options, std::string name)
    : recognizer_(std::move(recognizer)), options_(std::move(options)), name_(std::move(name)) {
  if (!recognizer_) throw std::invalid_argument("LinemodSource: there is no recognizer");
  engine::require_valid_options("LinemodSourceOptions", options_.validate());
  if (name_.empty()) name_ = options_.hs_test ? kHsName : kPlainName;
}

std::vector<kb::Observation> LinemodSource::observe(FrameContext& context) {
  const RgbdFrame& frame = context.frame();
  auto& shared = detail::FrameContextAccess::impl(context).linemod_matches;
  const auto earlier = std::find_if(shared.begin(), shared.end(), [&](const auto& m) {
    return m.recognizer == recognizer_.get() && match_alike(m.options, options_);
  });

  // The table the objects stand on, in the camera frame, for the refinement: the frame's,
  // when it was fitted, or the world's z = 0.
  RefinementOptions refinement = options_.refinement;
  if (const std::optional<Table>* table = context.fitted_table(); table && *table) {
    refinement.support_plane = (*table)->plane;
  } else {
    const Eigen::Isometry3d& world_from_camera = context.world_from_camera();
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

  std::vector<Detection> found;
  if (earlier != shared.end()) {
    found = options_.hs_test ? recognizer_->accept_by_hs(frame, earlier->detections)
                             : earlier->detections;
  } else {
    // Where to search: around this frame's segments, from the quick segmentation when no
    // source before this one segmented it.
    std::optional<ImageRegion> region;
    if (options_.recognize_around_segments && context.table()) {
      if (const std::vector<FoundSegment>* segments = context.segments()) {
        region = around(*segments, frame.width, options_.recognition_margin_px);
      } else {
        region = around(detail::segment_objects(detail::FrameContextAccess::cloud(context), frame,
                                                *context.table(), options_.quick_segmenter),
                        frame.width, options_.recognition_margin_px);
      }
    }
    found = region ? recognizer_->detect(frame, options_.threshold, *region)
                   : recognizer_->detect(frame, options_.threshold);
    // Refining costs more than the HS test, which needs only the image box: LINE-MOD&HS
    // refines what it accepts; plain LINE-MOD refines every match, and leaves them for a
    // LINE-MOD&HS source after it.
    if (options_.hs_test) {
      found = recognizer_->accept_by_hs(frame, std::move(found));
      refine(found);
    } else {
      refine(found);
      shared.push_back({recognizer_.get(), options_, found});
    }
  }

  // Where the frame was segmented, LINE-MOD&HS keeps what a segment agrees with.
  const std::vector<FoundSegment>* segments = context.segments();
  if (options_.hs_test && options_.segment_gate && segments != nullptr && context.table()) {
    const Table& table = *context.table();
    std::erase_if(found, [&](const Detection& d) {
      return !segment_agrees(d, recognizer_->model(d.model), *segments, table, options_);
    });
  }

  std::vector<kb::Observation> out;
  out.reserve(found.size());
  for (const Detection& d : found)
    out.push_back({context.time(),
                   to_recognition(*recognizer_, d, context.camera(), name_, options_.hs_test)});
  if (options_.upright)
    for (kb::Observation& o : out) {
      kb::Recognition& r = std::get<kb::Recognition>(o.what);
      r.orientation = standing_upright(r.orientation);
    }
  context.add_detections(name_, std::move(found));
  return out;
}

kb::Recognition to_recognition(const LinemodRecognizer& recognizer, const Detection& d,
                               const kb::CameraPose& camera, std::string source, bool color_known) {
  const ObjectModel& m = recognizer.model(d.model);
  const Eigen::Isometry3d world_from_model = camera.world_from_camera() * d.camera_from_model;
  kb::Recognition r;
  r.source = std::move(source);
  r.type = m.type;
  r.color = color_known ? m.color : "unknown";
  r.size = m.size;
  r.shape = m.shape.empty() ? "unknown" : m.shape;
  r.position = world_from_model.translation();
  r.orientation = Eigen::Quaterniond(world_from_model.linear()).normalized();
  r.extents = m.extents;
  r.similarity = d.similarity;
  return r;
}

}  // namespace scenekb::perception
