// The object models a recognizer knows, as a YAML file the user edits (no recompiling to
// add a block):
//
//     version: 1
//     models:
//       - name: cube_red            # unique; LINE-MOD's class
//         type: cube                # what a recognition reports
//         color: red
//         size: small
//         shape: box                # optional
//         box: [0.05, 0.05, 0.05]   # full edge lengths, metres; or
//       # cylinder: {radius: 0.025, height: 0.06}; or
//       # mesh: models/duck.ply     # relative to this file
//       # scale: 0.001              # with mesh: the file's units to metres
//         rgb: [200, 30, 30]        # for shapes without vertex colours
//     views:                        # optional: where training views are taken from
//       azimuths: 12
//       elevations_deg: [30, 50, 70]
//       distances_m: [0.8, 1.1]
#pragma once

#include <string>
#include <vector>

#include "scenekb/perception/linemod.h"

namespace scenekb::perception {

struct ModelFile {
  std::vector<ObjectModel> models;
  ViewSphere views;
  std::vector<std::string> meshes;  // the mesh files read, for a caller that writes files
};

/// Reads a model file (at most 16 MiB); meshes are loaded (or made) here. Sizes (box edges,
/// radius, height, a scaled mesh's largest extent) must be within 1 mm..10 m, distances
/// within 0.1..10 m, and models x views at most 20 000 (training renders each).
/// @throws PerceptionError with every mistake in the file, each at its line and column (a
/// missing, mistyped or repeated field, an unknown key, two shapes for one model, two models
/// of one name, a size out of range, a mesh that cannot be read), or naming the file that
/// cannot be read.
ModelFile read_model_file(const std::string& path);

}  // namespace scenekb::perception
