#include "scenekb/perception/perception.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "frame_context.h"
#include "scenekb/perception/segmentation_source.h"
#include "segment_objects.h"

namespace scenekb::perception {

namespace {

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

// The order the world model takes a frame's observations in (kb/observations.h's variant
// order): the camera, recognitions, segments, the tick.
int kind_rank(const kb::Observation& o) { return static_cast<int>(o.what.index()); }

// What a source reports must be what the world model takes, under the source's own name:
// a frame half applied (the camera and the recognitions before a NaN) would be worse than
// none, and a source must not speak for another. A segment without a source gets its name.
template <typename Scheduled>
void check_reported(const Scheduled& s, kb::Observation& o, double t) {
  const auto refuse = [&](const std::string& what) {
    throw std::logic_error("Perception: source '" + s.name + "' " + what);
  };
  if (std::holds_alternative<kb::CameraPose>(o.what) || std::holds_alternative<kb::Tick>(o.what))
    refuse("reported a camera pose or a tick, which are the runner's");
  if (o.t != t)
    refuse("reported an observation at " + std::to_string(o.t) + " on the frame of " +
           std::to_string(t));
  if (auto* g = std::get_if<kb::Segment>(&o.what); g != nullptr && g->source.empty())
    g->source = s.name;
  const std::string* said = nullptr;
  if (const auto* r = std::get_if<kb::Recognition>(&o.what)) said = &r->source;
  if (const auto* g = std::get_if<kb::Segment>(&o.what)) said = &g->source;
  if (said != nullptr && *said != s.name)
    refuse("reported an observation of source '" + *said + "'");
  if (std::string problem = kb::observation_problem(o); !problem.empty())
    refuse("reported what the world model cannot take: " + problem);
}

}  // namespace

engine::OptionProblems SourceSchedule::validate() const {
  engine::OptionProblems p;
  if (!(period_s >= 0)) p.push_back({"period_s", "must be >= 0 seconds"});
  if (!(start_after_s >= 0)) p.push_back({"start_after_s", "must be >= 0 seconds"});
  return p;
}

LinemodSourceOptions PerceptionOptions::linemod_source(bool hs_test) const {
  LinemodSourceOptions o;
  o.hs_test = hs_test;
  o.threshold = threshold;
  o.recognize_around_segments = recognize_around_segments;
  o.recognition_margin_px = recognition_margin_px;
  o.quick_segmenter = segmenter;
  o.quick_segmenter.clustering = Clustering::kEuclidean;
  o.refine_poses = refine_poses;
  o.refinement = refinement;
  o.segment_gate = segment_gate;
  o.upright = upright;
  return o;
}

engine::OptionProblems PerceptionOptions::validate() const {
  engine::OptionProblems p;
  // The fields are named as their sources are.
  engine::add_nested(p, SegmentationSource::kName, segmentation.validate());
  engine::add_nested(p, LinemodSource::kPlainName, linemod.validate());
  engine::add_nested(p, LinemodSource::kHsName, linemod_hs.validate());
  engine::add_nested(p, SegmentClassifier::kName, segment_classifier.validate());
  engine::add_nested(p, "classifier", classifier.validate());
  if (!(threshold >= 0 && threshold <= 1)) p.push_back({"threshold", "must be within 0..1"});
  if (recognition_margin_px < 0 || recognition_margin_px > 100000)
    p.push_back({"recognition_margin_px", "must be within 0..100000"});
  engine::add_nested(p, "segmenter", segmenter.validate());
  engine::add_nested(p, "refinement", refinement.validate());
  return p;
}

bool FrameResult::did_run(std::string_view source) const {
  return std::find(ran.begin(), ran.end(), source) != ran.end();
}

const std::vector<Detection>& FrameResult::detections_of(std::string_view source) const {
  static const std::vector<Detection> kNone;
  auto it = detections.find(source);
  return it == detections.end() ? kNone : it->second;
}

Perception::Perception(const SegmenterOptions& table) : table_options_(table) {
  detail::check(table_options_);
}

Perception::Perception(const PerceptionOptions& options,
                       const std::shared_ptr<const LinemodRecognizer>& recognizer)
    : table_options_(options.segmenter) {
  engine::require_valid_options("PerceptionOptions", options.validate());
  if ((options.linemod.enabled || options.linemod_hs.enabled) && !recognizer)
    throw std::invalid_argument(
        "Perception: a LINE-MOD source is enabled but there is no recognizer");
  if (options.segment_classifier.enabled && !recognizer)
    throw std::invalid_argument(
        "Perception: the segment classifier is enabled but there is no recognizer (whose "
        "models it names segments by)");
  if (options.segmentation.enabled)
    add(std::make_unique<SegmentationSource>(options.segmenter), options.segmentation);
  if (options.linemod.enabled)
    add(std::make_unique<LinemodSource>(recognizer, options.linemod_source(false)),
        options.linemod);
  if (options.linemod_hs.enabled)
    add(std::make_unique<LinemodSource>(recognizer, options.linemod_source(true)),
        options.linemod_hs);
  if (options.segment_classifier.enabled)
    add(std::make_unique<SegmentClassifier>(recognizer->models(), options.classifier),
        options.segment_classifier);
}

Perception::~Perception() = default;
Perception::Perception(Perception&&) noexcept = default;
Perception& Perception::operator=(Perception&&) noexcept = default;

void Perception::add(std::unique_ptr<Source> source, SourceSchedule schedule) {
  if (processing_)
    throw std::logic_error("Perception::add was called from a source, while a frame is processed");
  if (!source) throw std::invalid_argument("Perception::add: no source");
  std::string name = source->name();
  if (name.empty()) throw std::invalid_argument("Perception::add: a source needs a name");
  for (const Scheduled& s : sources_)
    if (s.name == name)
      throw std::invalid_argument("Perception::add: there is a source named '" + name +
                                  "' already");
  engine::require_valid_options("SourceSchedule of '" + name + "'", schedule.validate());
  sources_.push_back({std::move(source), std::move(name), schedule, std::nullopt});
}

std::vector<std::string> Perception::sources() const {
  std::vector<std::string> names;
  names.reserve(sources_.size());
  for (const Scheduled& s : sources_) names.push_back(s.name);
  return names;
}

FrameResult Perception::process(const RgbdFrame& frame, const std::optional<kb::CameraPose>& camera,
                                double t) {
  if (processing_)
    throw std::logic_error(
        "Perception::process was called from a source, while a frame is processed");
  if (!std::isfinite(t)) throw std::invalid_argument("Perception::process: the time is not finite");
  if (last_t_ && t < *last_t_)
    throw std::invalid_argument("Perception::process: time " + std::to_string(t) +
                                " is earlier than the last frame's, " + std::to_string(*last_t_));
  require_valid(frame, "Perception::process");

  FrameResult result;
  const double first = first_t_.value_or(t);
  std::vector<Scheduled*> due;
  for (Scheduled& s : sources_)
    if (is_due(s.schedule, s.last_run, first, t)) due.push_back(&s);
  // Called on the way out of a frame done: what ran, ran at `t`.
  auto done = [&] {
    first_t_ = first;
    last_t_ = t;
    for (Scheduled* s : due) s->last_run = t;
  };
  if (due.empty()) {
    done();
    return result;
  }

  // The world frame: the caller's, or the table's.
  processing_ = true;
  struct Done {
    bool& flag;
    ~Done() { flag = false; }
  } done_processing{processing_};
  FrameContext context(frame, t, table_options_);
  if (camera) {
    context.set_camera(*camera);
  } else if (const std::optional<Table>& table = context.table()) {
    context.set_camera(table->camera_pose);
  } else {
    // No world frame: nothing can be placed in it. No source ran, and each stays due.
    first_t_ = first;
    last_t_ = t;
    return result;
  }

  result.observations.push_back({t, context.camera()});
  for (Scheduled* s : due) {
    std::vector<kb::Observation> found = s->source->observe(context);
    for (kb::Observation& o : found) check_reported(*s, o, t);
    result.observations.insert(result.observations.end(), std::make_move_iterator(found.begin()),
                               std::make_move_iterator(found.end()));
    result.ran.push_back(s->name);
  }
  result.observations.push_back({t, kb::Tick{}});
  std::stable_sort(result.observations.begin(), result.observations.end(),
                   [](const kb::Observation& a, const kb::Observation& b) {
                     return kind_rank(a) < kind_rank(b);
                   });

  FrameContext::Impl& found = detail::FrameContextAccess::impl(context);
  if (found.table) result.table = std::move(*found.table);
  if (found.segments) result.segments = std::move(*found.segments);
  result.detections = std::move(found.detections);
  done();
  return result;
}

}  // namespace scenekb::perception
