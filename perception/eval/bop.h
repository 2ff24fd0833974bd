// Reading a scene of a BOP dataset (Hodan et al., the benchmark for 6D object pose
// estimation; format in bop_toolkit's docs/bop_datasets_format.md): each image's camera and
// the ground-truth poses of the objects in it, to evaluate recognition on real images.
//
//     perception::BopScene scene = perception::read_bop_scene("bop_lmo/test/000002");
//     for (const perception::BopImage& image : scene.images) ... image.rgb_path ...
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

struct BopObject {
  int object_id = 0;  // obj_id: the model is models/obj_<6 digits>.ply
  /// Model (millimetres in the files, metres here) to camera.
  Eigen::Isometry3d camera_from_model = Eigen::Isometry3d::Identity();
};

struct BopImage {
  int image_id = 0;
  std::string rgb_path;  // rgb/<6 digits>.png, whether it exists or not
  Intrinsics intrinsics;
  std::vector<BopObject> objects;
};

struct BopScene {
  std::vector<BopImage> images;  // by image id
};

/// Reads `scene_dir`/scene_camera.json and scene_gt.json. Images that have an rgb/ file are
/// listed (a subset of a scene may be present); their camera and their ground truth must be
/// in the two files. `width` and `height` are the images'.
/// @throws PerceptionError naming the file: unreadable, not JSON (with its line and column),
/// a missing or mistyped field, an image of scene_camera.json without ground truth.
BopScene read_bop_scene(const std::string& scene_dir, int width = 640, int height = 480);

/// The path of a BOP model: `models_dir`/obj_000009.ply for object 9.
std::string bop_model_path(const std::string& models_dir, int object_id);

}  // namespace scenekb::perception
