#include "scenekb/perception/model_file.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenekb/perception/errors.h"
#include "yaml_file_reader.h"

namespace scenekb::perception {

namespace {

// The largest model file read: a page of models is a few kilobytes.
constexpr std::uintmax_t kMostModelFileBytes = std::uintmax_t{16} << 20;

// A mistake ends the entry it is in (a model, the views), not the file: every entry is read,
// and all the mistakes are reported at once.
class Reader : public detail::YamlFileReader {
 public:
  using YamlFileReader::YamlFileReader;

  ObjectModel model(const YAML::Node& n) {
    if (!n.IsMap()) fail(n, "a model must be a map");
    only_keys(n,
              {"name", "type", "color", "size", "shape", "box", "cylinder", "mesh", "scale", "rgb"},
              "a model");
    ObjectModel m;
    m.name = text(n, "name", true);
    if (m.name.empty()) fail(n["name"], "a model's name must not be empty");
    m.type = text(n, "type", true);
    m.color = text(n, "color", true);
    m.size = text(n, "size", true);
    m.shape = text(n, "shape", false);
    const int shapes = (n["box"] ? 1 : 0) + (n["cylinder"] ? 1 : 0) + (n["mesh"] ? 1 : 0);
    if (shapes != 1) fail(n, "model '" + m.name + "' needs exactly one of box, cylinder, mesh");
    if (n["scale"] && !n["mesh"]) fail(n["scale"], "'scale' goes with 'mesh'");
    if (std::optional<Shape> shape = box_or_cylinder(n)) {
      m.extents = shape->extents;
      m.mesh = std::move(shape->mesh);
      if (m.shape.empty()) m.shape = shape->name;
    } else {
      const YAML::Node mesh = n["mesh"];
      if (!mesh.IsScalar()) fail(mesh, "mesh must be a file name");
      std::filesystem::path file(mesh.as<std::string>());
      if (file.is_relative()) file = std::filesystem::path(path()).parent_path() / file;
      const double scale = n["scale"] ? number(n["scale"], "scale", true) : 1.0;
      std::shared_ptr<TriangleMesh> loaded;
      try {
        loaded = std::make_shared<TriangleMesh>(load_ply(file.string(), scale));
        meshes_.push_back(file.string());
      } catch (const PerceptionError& e) {
        std::string why;
        for (const rules::Diagnostic& d : e.diagnostics().all())
          why += (why.empty() ? "" : "; ") + d.location.to_string() + ": " + d.message;
        fail(mesh, "the mesh cannot be used: " + why);
      }
      m.extents = extents_of(*loaded);
      check_size(mesh, "the scaled mesh's largest extent", m.extents.maxCoeff());
      m.mesh = std::move(loaded);
    }
    if (const YAML::Node c = n["rgb"]) m.rgb = rgb(c);
    return m;
  }

  ViewSphere views(const YAML::Node& n) {
    if (!n.IsMap()) fail(n, "views must be a map");
    only_keys(n, {"azimuths", "elevations_deg", "distances_m"}, "views");
    ViewSphere v;
    if (const YAML::Node a = n["azimuths"]) {
      const double count = number(a, "azimuths", true);
      if (count != std::floor(count) || count > 360) fail(a, "azimuths must be a whole 1..360");
      v.azimuths = static_cast<int>(count);
    }
    if (const YAML::Node e = n["elevations_deg"]) {
      v.elevations_deg = numbers(e, "elevations_deg", 0, false);
      for (double d : v.elevations_deg)
        if (d < -90 || d > 90) fail(e, "elevations_deg must be within -90..90");
    }
    if (const YAML::Node d = n["distances_m"]) {
      v.distances_m = numbers(d, "distances_m", 0, true);
      for (double x : v.distances_m)
        if (x < 0.1 || x > 10) fail(d, "distances_m must be within 0.1..10 m");
    }
    return v;
  }

  ModelFile read() {
    ModelFile file;
    read_root(kMostModelFileBytes, "a model file's",
              [&](const YAML::Node& root) { file = entries(root); });
    file.meshes = meshes_;
    return file;
  }

 private:
  // The file's sections, each model read whole or abandoned at its first mistake.
  ModelFile entries(const YAML::Node& root) {
    if (!root.IsMap()) fail(root, "a model file must be a map with 'version' and 'models'");
    only_keys(root, {"version", "models", "views"}, "the model file");
    if (!root["version"] || root["version"].as<std::string>() != "1")
      fail(root, "missing 'version: 1' at the top of the model file");
    const YAML::Node list = root["models"];
    if (!list || !list.IsSequence() || list.size() == 0)
      fail(root, "'models' must be a non-empty list");
    ModelFile file;
    std::set<std::string> names;
    for (const YAML::Node& n : list) {
      entry([&] {
        ObjectModel m = model(n);
        if (!names.insert(m.name).second) fail(n, "a second model named '" + m.name + "'");
        file.models.push_back(std::move(m));
      });
    }
    if (const YAML::Node v = root["views"]) entry([&] { file.views = views(v); });
    // Training renders every model from every view: bound it, so that a slip of the
    // keyboard does not cost hours.
    const std::size_t renders = file.models.size() * static_cast<std::size_t>(file.views.azimuths) *
                                file.views.elevations_deg.size() * file.views.distances_m.size();
    if (renders > kMostRenders)
      fail(root["views"] ? root["views"] : list,
           std::to_string(renders) +
               " training views (models x azimuths x elevations x "
               "distances) is more than " +
               std::to_string(kMostRenders));
    return file;
  }

  std::vector<std::string> meshes_;
  static constexpr std::size_t kMostRenders = 20000;
};

}  // namespace

ModelFile read_model_file(const std::string& path) { return Reader(path).read(); }

}  // namespace scenekb::perception
