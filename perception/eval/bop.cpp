#include "eval/bop.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "scenekb/perception/errors.h"

namespace scenekb::perception {

namespace {

using nlohmann::json;

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw PerceptionError(path, "cannot read it");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw PerceptionError(path, e.what());
  }
}

// `n` numbers from field `name` of `node`.
std::vector<double> numbers(const json& node, const char* name, std::size_t n,
                            const std::string& path, const std::string& where) {
  const auto field = node.find(name);
  if (field == node.end() || !field->is_array() || field->size() != n)
    throw PerceptionError(
        path, where + ": '" + name + "' must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> values;
  for (const json& v : *field) {
    if (!v.is_number()) throw PerceptionError(path, where + ": '" + name + "' holds a non-number");
    values.push_back(v.get<double>());
  }
  return values;
}

std::string six_digits(int id) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d", id);
  return name;
}

}  // namespace

std::string bop_model_path(const std::string& models_dir, int object_id) {
  return (std::filesystem::path(models_dir) / ("obj_" + six_digits(object_id) + ".ply")).string();
}

BopScene read_bop_scene(const std::string& scene_dir, int width, int height) {
  const std::filesystem::path dir(scene_dir);
  const std::string camera_path = (dir / "scene_camera.json").string(),
                    truth_path = (dir / "scene_gt.json").string();
  const json cameras = read_json(camera_path), truth = read_json(truth_path);
  if (!cameras.is_object()) throw PerceptionError(camera_path, "must be an object by image id");
  if (!truth.is_object()) throw PerceptionError(truth_path, "must be an object by image id");

  std::map<int, BopImage> images;
  for (const auto& [key, camera] : cameras.items()) {
    int id = 0;
    try {
      std::size_t used = 0;
      id = std::stoi(key, &used);
      if (used != key.size()) throw std::invalid_argument(key);
    } catch (const std::logic_error&) {
      throw PerceptionError(camera_path, "'" + key + "' is not an image id");
    }
    const std::filesystem::path rgb = dir / "rgb" / (six_digits(id) + ".png");
    if (!std::filesystem::exists(rgb)) continue;
    const std::string where = "image " + key;
    const std::vector<double> k = numbers(camera, "cam_K", 9, camera_path, where);
    BopImage image;
    image.image_id = id;
    image.rgb_path = rgb.string();
    image.intrinsics = Intrinsics{k[0], k[4], k[2], k[5], width, height};
    if (!(image.intrinsics.fx > 0 && image.intrinsics.fy > 0))
      throw PerceptionError(camera_path, where + ": the focal lengths must be positive");
    const auto objects = truth.find(key);
    if (objects == truth.end() || !objects->is_array())
      throw PerceptionError(truth_path, "has no list of objects for " + where);
    for (const json& o : *objects) {
      if (!o.is_object() || !o.contains("obj_id") || !o["obj_id"].is_number_integer())
        throw PerceptionError(truth_path, where + ": an object without an integer 'obj_id'");
      const std::vector<double> r = numbers(o, "cam_R_m2c", 9, truth_path, where);
      const std::vector<double> t = numbers(o, "cam_t_m2c", 3, truth_path, where);
      BopObject object;
      object.object_id = o["obj_id"].get<int>();
      Eigen::Matrix3d rotation;
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) rotation(row, col) = r[3 * row + col];  // row-major
      object.camera_from_model.linear() = rotation;
      object.camera_from_model.translation() = Eigen::Vector3d(t[0], t[1], t[2]) * 0.001;
      image.objects.push_back(object);
    }
    images.emplace(id, std::move(image));
  }
  BopScene scene;
  for (auto& [id, image] : images) scene.images.push_back(std::move(image));
  return scene;
}

}  // namespace scenekb::perception
