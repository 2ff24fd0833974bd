// A scenario run as the robot runs it: each frame rendered by the synthetic camera (fresh
// noise, the scenario's light and head), then perceived by the runner's sources at their own
// rates, from the head's known pose. What the world model takes is the frame's
// observations; the truth of the table comes with them, for measuring.
//
//     perception::Episode episode(perception::read_scenario("episode.yaml"));
//     kb::WorldModel model("rules/tabletop.yaml");
//     perception::EpisodeFrame f;
//     while (episode.next(f)) model.observe(f.perceived.observations);
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>

#include "scenekb/perception/linemod.h"
#include "scenekb/perception/perception.h"
#include "scenekb/perception/scenario.h"
#include "scenekb/perception/scenario_state.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {

struct EpisodeOptions {
  /// The sources, as the runs have them by default: segmentation and LINE-MOD&HS
  /// at 0.95 on every frame.
  PerceptionOptions perception;
  /// Used as given when set (loaded templates, say); otherwise trained from the scenario's
  /// models and views for the camera. With no models, the LINE-MOD sources and the segment
  /// classifier are off.
  std::shared_ptr<const LinemodRecognizer> recognizer;
  Intrinsics intrinsics;
};

/// One frame of an episode: its time, the table then, the rendering, and what perception
/// made of it.
struct EpisodeFrame {
  std::size_t index = 0;
  double t = 0;
  ScenarioState state;
  RenderedFrame rendered;
  FrameResult perceived;
  /// Wall time spent rendering and perceiving it (for progress lines and benchmarks).
  std::chrono::duration<double> render_time{0}, perceive_time{0};
};

class Episode {
 public:
  /// Trains the recognizer when one is needed and none is given (seconds for a few models).
  /// @throws engine::InvalidOptions for perception options with a problem;
  /// std::invalid_argument for a recognizer that cannot be trained from the models.
  explicit Episode(Scenario scenario, EpisodeOptions options = {});
  ~Episode();
  Episode(Episode&&) noexcept;
  Episode& operator=(Episode&&) noexcept;

  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] std::size_t frame_count() const { return frames_; }
  /// The recognizer in use; null when neither LINE-MOD source nor the classifier runs.
  [[nodiscard]] const std::shared_ptr<const LinemodRecognizer>& recognizer() const {
    return recognizer_;
  }
  /// Renders and perceives the next frame into `frame` (its buffers reused); false, and
  /// `frame` untouched, after the last.
  bool next(EpisodeFrame& frame);

 private:
  Scenario scenario_;
  std::shared_ptr<const LinemodRecognizer> recognizer_;
  SyntheticCamera camera_;
  Perception perception_;
  std::size_t frames_ = 0;
  std::size_t next_ = 0;
};

}  // namespace scenekb::perception
