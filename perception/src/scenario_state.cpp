#include "scenekb/perception/scenario_state.h"

#include <cmath>
#include <map>
#include <numbers>
#include <variant>

namespace scenekb::perception {

namespace {

Eigen::Isometry3d pose_of(const Eigen::Vector3d& position, double yaw_deg) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = position;
  pose.linear() = Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180, Eigen::Vector3d::UnitZ())
                      .toRotationMatrix();
  return pose;
}

}  // namespace

ScenarioState state_at(const Scenario& scenario, double t) {
  ScenarioState state;
  state.head = scenario.camera;
  state.illumination = scenario.render.illumination;
  std::map<std::string, int> ids;  // a name keeps its id when it is put back
  auto find = [&state](const std::string& name) {
    for (std::size_t i = 0; i < state.truth.size(); ++i)
      if (state.truth[i].name == name) return i;
    return state.truth.size();  // read_scenario checked that it is on the table
  };
  for (const ScenarioStep& step : scenario.steps) {
    if (step.t > t) break;
    ++state.steps_done;
    if (const auto* p = std::get_if<Place>(&step.what)) {
      const int id = ids.emplace(p->object.name, static_cast<int>(ids.size()) + 1).first->second;
      state.scene.objects.push_back(
          {id, p->object.mesh, pose_of(p->position, p->yaw_deg), p->object.color});
      state.truth.push_back({p->object.name, p->object.model, id, p->position, p->yaw_deg});
    } else if (const auto* r = std::get_if<Remove>(&step.what)) {
      const std::size_t i = find(r->name);
      state.scene.objects.erase(state.scene.objects.begin() + static_cast<std::ptrdiff_t>(i));
      state.truth.erase(state.truth.begin() + static_cast<std::ptrdiff_t>(i));
    } else if (const auto* m = std::get_if<Move>(&step.what)) {
      const std::size_t i = find(m->name);
      PlacedObject& o = state.truth[i];
      o.position = m->position;
      if (m->yaw_deg) o.yaw_deg = *m->yaw_deg;
      state.scene.objects[i].pose = pose_of(o.position, o.yaw_deg);
    } else if (const auto* h = std::get_if<TurnHead>(&step.what)) {
      state.head = h->head;
    } else {
      state.illumination = std::get<Light>(step.what).illumination;
    }
  }
  return state;
}

std::size_t frame_count(const Scenario& scenario) {
  return static_cast<std::size_t>(std::floor(scenario.end * scenario.rate_hz + 1e-9)) + 1;
}

double frame_time(const Scenario& scenario, std::size_t k) {
  return static_cast<double>(k) / scenario.rate_hz;
}

RenderOptions frame_render_options(const Scenario& scenario, const ScenarioState& state,
                                   std::size_t k) {
  RenderOptions options = scenario.render;
  options.illumination = state.illumination;
  // Scenarios of neighbouring seeds do not share frames' noise: a frame's seed steps by a
  // prime larger than a scenario's frames (10^6 at most).
  options.seed = scenario.seed * 1'000'003ULL + k;
  return options;
}

}  // namespace scenekb::perception
