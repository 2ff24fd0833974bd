// What the synthetic camera sees at a time of a scenario: its steps up to then applied to an
// empty table. So an episode is rendered frame by frame from its file, and each frame comes
// with the truth a measurement compares the world model with.
//
//     const perception::Scenario s = perception::read_scenario("episode.yaml");
//     perception::SyntheticCamera camera;
//     for (std::size_t k = 0; k < perception::frame_count(s); ++k) {
//       const perception::ScenarioState now = perception::state_at(s, perception::frame_time(s,
//       k)); camera.set_options(perception::frame_render_options(s, now, k)); const
//       perception::RenderedFrame f = camera.render(now.scene, now.head.camera_pose());
//       ...
//     }
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenekb/perception/scenario.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {

/// An object on the table, as placed and moved: what a measurement compares the KB with.
struct PlacedObject {
  std::string name;
  std::string model;  // empty for a shape of its own
  int id = 0;         // its id in the ground-truth image: one per name, from 1 in order placed
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0;
};

struct ScenarioState {
  TabletopScene scene;              // the objects on the table, in the order placed
  std::vector<PlacedObject> truth;  // the same objects, one for one
  Head head;
  double illumination = 1.0;
  int steps_done = 0;  // how many steps are at or before the time
};

/// The scene after every step at or before `t`.
ScenarioState state_at(const Scenario& scenario, double t);

/// The frames of a scenario: at k / rate_hz for k = 0, 1, ... up to its end.
std::size_t frame_count(const Scenario& scenario);
double frame_time(const Scenario& scenario, std::size_t k);

/// The scenario's render options for frame `k` in `state`: its illumination, and a seed of
/// the frame's own (from the scenario's seed), so that noise changes from frame to frame and
/// a run is repeated exactly.
RenderOptions frame_render_options(const Scenario& scenario, const ScenarioState& state,
                                   std::size_t k);

}  // namespace scenekb::perception
