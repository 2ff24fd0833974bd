#include "scenekb/perception/episode.h"

#include <utility>

namespace scenekb::perception {

namespace {

using Clock = std::chrono::steady_clock;

// The recognizer the sources need: the one given, or one trained from the scenario's
// models; none when neither LINE-MOD source nor the segment classifier is on, or the
// scenario has no models to recognise.
std::shared_ptr<const LinemodRecognizer> recognizer_for(const Scenario& scenario,
                                                        EpisodeOptions& options) {
  PerceptionOptions& p = options.perception;
  if (options.recognizer) return options.recognizer;
  if (scenario.models.models.empty()) {
    p.linemod.enabled = false;
    p.linemod_hs.enabled = false;
    p.segment_classifier.enabled = false;
    return nullptr;
  }
  if (!p.linemod.enabled && !p.linemod_hs.enabled && !p.segment_classifier.enabled) return nullptr;
  return std::make_shared<const LinemodRecognizer>(scenario.models.models, scenario.models.views,
                                                   options.intrinsics);
}

}  // namespace

Episode::Episode(Scenario scenario, EpisodeOptions options)
    : scenario_(std::move(scenario)),
      recognizer_(recognizer_for(scenario_, options)),
      camera_(options.intrinsics, scenario_.render),
      perception_(options.perception, recognizer_),
      frames_(perception::frame_count(scenario_)) {}

Episode::~Episode() = default;
Episode::Episode(Episode&&) noexcept = default;
Episode& Episode::operator=(Episode&&) noexcept = default;

bool Episode::next(EpisodeFrame& frame) {
  if (next_ >= frames_) return false;
  const std::size_t k = next_;
  frame.index = k;
  frame.t = frame_time(scenario_, k);
  frame.state = state_at(scenario_, frame.t);
  const Clock::time_point start = Clock::now();
  camera_.set_options(frame_render_options(scenario_, frame.state, k));
  camera_.render(frame.state.scene, frame.state.head.camera_pose(camera_.intrinsics()),
                 frame.rendered);
  const Clock::time_point rendered = Clock::now();
  // The robot knows where its head looks: the world frame is the table's, not refitted.
  frame.perceived = perception_.process(frame.rendered.frame, frame.rendered.camera, frame.t);
  frame.render_time = rendered - start;
  frame.perceive_time = Clock::now() - rendered;
  ++next_;
  return true;
}

}  // namespace scenekb::perception
