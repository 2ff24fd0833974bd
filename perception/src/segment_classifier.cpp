#include "scenekb/perception/segment_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "footprint_sides.h"
#include "hue.h"
#include "scenekb/kb/geometry.h"

namespace scenekb::perception {

namespace {

using detail::hsv_of;
using detail::hue_distance;

// The area of the convex hull of the points over that of their box's footprint (x by y):
// 1 for a full rectangle, pi/4 for a disc in its square.
double hull_fill(const std::vector<cv::Point2f>& points, double x, double y) {
  if (points.size() < 3 || !(x * y > 0)) return 1;
  std::vector<cv::Point2f> hull;
  cv::convexHull(points, hull);
  return std::clamp(cv::contourArea(hull) / (x * y), 0.0, 1.0);
}

bool alike(const ObjectModel& a, const ObjectModel& b) {
  return a.type == b.type && a.color == b.color && a.size == b.size;
}

}  // namespace

engine::OptionProblems SegmentClassifierOptions::validate() const {
  engine::OptionProblems p;
  if (!(height_tolerance_m > 0 && height_tolerance_m <= 1))
    p.push_back({"height_tolerance_m", "must be within 0 < m <= 1"});
  if (!(footprint_tolerance_m > 0 && footprint_tolerance_m <= 1))
    p.push_back({"footprint_tolerance_m", "must be within 0 < m <= 1"});
  if (!(fill_tolerance > 0 && fill_tolerance <= 1))
    p.push_back({"fill_tolerance", "must be within 0 < f <= 1"});
  if (!(hue_tolerance_deg > 0 && hue_tolerance_deg <= 180))
    p.push_back({"hue_tolerance_deg", "must be within 0 < degrees <= 180"});
  if (!(min_saturation >= 0 && min_saturation <= 1))
    p.push_back({"min_saturation", "must be within 0..1"});
  if (!(ambiguity >= 0 && ambiguity <= 1)) p.push_back({"ambiguity", "must be within 0..1"});
  if (min_points < 1) p.push_back({"min_points", "must be at least 1"});
  if (!(similarity_floor >= 0 && similarity_floor <= 1))
    p.push_back({"similarity_floor", "must be within 0..1"});
  if (!(explained_margin_m >= 0 && explained_margin_m <= 1))
    p.push_back({"explained_margin_m", "must be within 0..1 m"});
  return p;
}

BlockShape model_shape(const ObjectModel& model) {
  BlockShape shape;
  shape.footprint = detail::footprint_sides(model.extents);
  shape.height = model.extents.z();
  Eigen::Vector3d rgb(model.rgb[0], model.rgb[1], model.rgb[2]);
  if (model.mesh) {
    std::vector<cv::Point2f> top;
    top.reserve(model.mesh->vertices.size());
    for (const Eigen::Vector3f& v : model.mesh->vertices) top.emplace_back(v.x(), v.y());
    shape.fill = hull_fill(top, model.extents.x(), model.extents.y());
    if (!model.mesh->vertex_colors.empty()) {
      rgb.setZero();
      for (const Rgb& c : model.mesh->vertex_colors) rgb += Eigen::Vector3d(c[0], c[1], c[2]);
      rgb /= static_cast<double>(model.mesh->vertex_colors.size());
    }
  }
  const detail::Hsv hsv = hsv_of(rgb.x(), rgb.y(), rgb.z());
  shape.hsv = {hsv.hue, hsv.saturation, hsv.value};
  return shape;
}

double misfit(const BlockShape& segment, const BlockShape& model,
              const SegmentClassifierOptions& options) {
  const double side = options.footprint_tolerance_m;
  double worst = std::max({std::abs(segment.height - model.height) / options.height_tolerance_m,
                           std::abs(segment.footprint.y() - model.footprint.y()) / side,
                           std::abs(segment.footprint.x() - model.footprint.x()) / (2 * side),
                           std::abs(segment.fill - model.fill) / options.fill_tolerance});
  const bool segment_hued = segment.hsv.y() >= options.min_saturation;
  const bool model_hued = model.hsv.y() >= options.min_saturation;
  if (segment_hued != model_hued) return std::numeric_limits<double>::infinity();
  if (segment_hued)
    worst =
        std::max(worst, hue_distance(segment.hsv.x(), model.hsv.x()) / options.hue_tolerance_deg);
  return worst;
}

std::optional<SegmentClass> classify(const BlockShape& segment,
                                     const std::vector<BlockShape>& models,
                                     const std::vector<ObjectModel>& objects,
                                     const SegmentClassifierOptions& options) {
  if (models.size() != objects.size())
    throw std::invalid_argument("classify: a shape for each model is needed");
  std::vector<double> misfits(models.size());
  std::size_t best = models.size();
  for (std::size_t k = 0; k < models.size(); ++k) {
    misfits[k] = misfit(segment, models[k], options);
    if (misfits[k] <= 1 && (best == models.size() || misfits[k] < misfits[best])) best = k;
  }
  if (best == models.size()) return std::nullopt;
  for (std::size_t k = 0; k < models.size(); ++k)
    if (!alike(objects[k], objects[best]) && misfits[k] <= 1 &&
        misfits[k] - misfits[best] < options.ambiguity)
      return std::nullopt;
  return SegmentClass{best, misfits[best]};
}

SegmentClassifier::SegmentClassifier(std::vector<ObjectModel> models,
                                     SegmentClassifierOptions options, std::string name)
    : models_(std::move(models)), options_(std::move(options)), name_(std::move(name)) {
  engine::require_valid_options("SegmentClassifierOptions", options_.validate());
  if (models_.empty())
    throw std::invalid_argument("SegmentClassifier: no models to name segments by");
  shapes_.reserve(models_.size());
  for (const ObjectModel& m : models_) shapes_.push_back(model_shape(m));
}

std::vector<kb::Observation> SegmentClassifier::observe(FrameContext& context) {
  const std::vector<FoundSegment>* segments = context.segments();
  const std::optional<Table>* fitted = context.fitted_table();
  if (segments == nullptr || fitted == nullptr || !*fitted) return {};
  const Table& table = **fitted;
  const Eigen::Isometry3d world_from_table =
      context.world_from_camera() * table.table_from_camera.inverse();
  // Where the named source's detections are, in the table frame.
  std::vector<Eigen::Vector3d> explained;
  if (!options_.unless_recognized_by.empty())
    if (const std::vector<Detection>* d = context.detections(options_.unless_recognized_by))
      for (const Detection& detection : *d)
        explained.push_back(table.table_from_camera * detection.camera_from_model.translation());

  const RgbdFrame& frame = context.frame();
  std::vector<kb::Observation> out;
  std::vector<cv::Point2f> footprint;
  for (const FoundSegment& found : *segments) {
    const kb::Segment& s = found.segment;
    if (s.points < options_.min_points) continue;
    const kb::OrientedBox grown{
        s.centroid, s.orientation,
        s.extents + Eigen::Vector3d::Constant(2 * options_.explained_margin_m)};
    const bool is_explained = std::any_of(explained.begin(), explained.end(),
                                          [&](const auto& c) { return kb::contains(grown, c); });
    if (is_explained) continue;

    footprint.clear();
    footprint.reserve(found.indices.size());
    for (int i : found.indices) {
      const Eigen::Vector3d q = table.table_from_camera * frame.points[i].cast<double>();
      footprint.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
    }
    BlockShape shape;
    shape.footprint = detail::footprint_sides(s.extents);
    shape.height = s.extents.z();
    shape.fill = hull_fill(footprint, s.extents.x(), s.extents.y());
    shape.hsv = s.hsv;
    const std::optional<SegmentClass> named = classify(shape, shapes_, models_, options_);
    if (!named) continue;

    const ObjectModel& m = models_[named->model];
    // The model's box turned onto the segment's: its longer side along the segment's.
    Eigen::Matrix3d table_from_model = s.orientation.normalized().toRotationMatrix();
    if ((m.extents.x() >= m.extents.y()) != (s.extents.x() >= s.extents.y()))
      table_from_model =
          table_from_model *
          Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    kb::Recognition r;
    r.source = name_;
    r.type = m.type;
    r.color = m.color;
    r.size = m.size;
    r.shape = m.shape.empty() ? "unknown" : m.shape;
    r.position = world_from_table * s.centroid;
    r.orientation = Eigen::Quaterniond(world_from_table.linear() * table_from_model).normalized();
    r.extents = m.extents;
    r.similarity = 1 - (1 - options_.similarity_floor) * named->misfit;
    out.push_back({context.time(), std::move(r)});
  }
  return out;
}

}  // namespace scenekb::perception
