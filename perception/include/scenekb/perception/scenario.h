// A construction episode as a YAML file the user writes: what the synthetic camera sees, and
// when (objects placed, removed and moved, the head turned, the light changed), so that the
// whole path, camera to world model, can be run, recorded and repeated:
//
//     version: 1
//     models: blocks.yaml        # a model file (model_file.h), relative to this file
//     rules: my_rules.yaml       # optional; default: the tabletop rule file
//     camera: {position: [-0.7, 0.0, 0.6], pan_deg: 0, tilt_deg: 40}   # Head's convention
//     render: {noise_scale: 1.0, illumination: 1.0, color_noise: 2.0}  # optional
//     seed: 0                    # optional (noise and jitter)
//     rate_hz: 30                # optional, frames per second of scenario time
//     end: 14.0                  # optional, seconds; default the last step + 3 s
//     steps:                     # in time order
//       - {t: 0.0, place: {name: a, model: cube_red, position: [0.0, 0.0, 0.025], yaw_deg: 0}}
//       - {t: 4.0, place: {name: c, box: [0.06, 0.04, 0.03], rgb: [240, 200, 20],
//                          position: [0.1, 0.0, 0.015]}}
//       - {t: 6.0, remove: a}
//       - {t: 7.0, move: {name: c, position: [0.1, 0.1, 0.015], yaw_deg: 20}}
//       - {t: 9.0, head: {pan_deg: 25, tilt_deg: 40}}
//       - {t: 11.0, light: {illumination: 0.6}}
//
// Positions are an object's centre in the table frame (metres, z up, the table top at
// z = 0); `yaw_deg` turns it about z. A placed object names a model of the model file, or
// gives its own shape (`box` or `cylinder: {radius, height}`) and `rgb`: an object no
// recognizer knows, seen by segmentation alone. A name removed may be placed again (a block
// put back).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "scenekb/engine/source_location.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/mesh.h"
#include "scenekb/perception/model_file.h"
#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {

/// What a `place` puts on the table.
struct ScenarioObject {
  std::string name;
  std::string model;  // the model file's name for it; empty for a shape of its own
  std::shared_ptr<const TriangleMesh> mesh;
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
  Rgb color{200, 200, 200};
};

struct Place {
  ScenarioObject object;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0;
};
struct Remove {
  std::string name;
};
struct Move {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::optional<double> yaw_deg;  // absent: the object keeps its yaw
};
/// The head after the step: what the step gave, the rest as it was.
struct TurnHead {
  Head head;
};
struct Light {
  double illumination = 1.0;
};

struct ScenarioStep {
  double t = 0;
  std::variant<Place, Remove, Move, TurnHead, Light> what;
  engine::SourceLocation at;  // the step in the file
};

struct Scenario {
  std::string path;
  std::string models_path;  // resolved; empty when the scenario names no model file
  ModelFile models;         // read from models_path
  std::string rules_path;   // resolved; empty for the tabletop rule file
  Head camera;              // at t = 0
  RenderOptions render;     // its seed is the scenario's
  std::uint64_t seed = 0;
  double rate_hz = 30;
  double end = 0;  // seconds; the last frame is at or before it
  std::vector<ScenarioStep> steps;
};

/// Reads a scenario (at most 16 MiB) and the model file it names.
/// @throws PerceptionError with every mistake, each at its line and column: a missing,
/// mistyped, repeated or unknown field; a step out of time order, or with no or two actions;
/// a model the model file does not have, a shape with a model or without `rgb`; a name placed
/// twice, or removed or moved while not on the table; a number out of its range (positions
/// within 10 m, z >= 0; pan within -180..180, tilt -90..90 degrees; a rate within 0..1000 Hz;
/// an end before the last step, or more than 10^6 frames); a model file that cannot be read
/// (its own mistakes quoted) or a rule file that is not a regular file (the rule file is read
/// where it is used).
Scenario read_scenario(const std::string& path);

}  // namespace scenekb::perception
