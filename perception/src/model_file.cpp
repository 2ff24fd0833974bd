#include "scenekb/perception/model_file.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <system_error>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "scenekb/perception/errors.h"
#include "scenekb/rules/yaml_text.h"

namespace scenekb::perception {

namespace {

// A mistake ends the entry it is in (a model, the views), not the file: every entry is read,
// and all the mistakes are reported at once.
struct Abandon {};

// The largest model file read: a page of models is a few kilobytes.
constexpr std::uintmax_t kMostModelFileBytes = std::uintmax_t{16} << 20;

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  // Records the mistake at `at` and abandons the entry.
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) {
    const YAML::Mark m = at.Mark();
    diagnostics_.error({path_, m.line + 1, m.column + 1}, message);
    throw Abandon{};
  }

  // Reads one entry with `read`; a mistake in it, already recorded by fail(), ends only that
  // entry.
  template <class Read>
  static void entry(Read&& read) {
    try {
      std::forward<Read>(read)();
    } catch (const Abandon&) {  // NOLINT(bugprone-empty-catch): fail() recorded the mistake
    }
  }

  // yaml-cpp keeps the first of two equal keys and drops the second without a word: a
  // second `box:` (or `views:`) would be ignored. Both are refused here.
  void only_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                 const std::string& what) {
    std::set<std::string> seen;
    for (const auto& entry : map) {
      if (!entry.first.IsScalar()) fail(entry.first, "a key must be a word, in " + what);
      const std::string key = entry.first.as<std::string>();
      if (allowed.count(key) == 0) fail(entry.first, "unknown key '" + key + "' in " += what);
      if (!seen.insert(key).second) fail(entry.first, "a second '" + key + "' in " += what);
    }
  }

  std::string text(const YAML::Node& map, const char* key, bool required) {
    const YAML::Node n = map[key];
    if (!n) {
      if (required) fail(map, std::string("missing '") + key + "'");
      return {};
    }
    if (!n.IsScalar()) fail(n, std::string("'") + key + "' must be a word");
    return n.as<std::string>();
  }

  double number(const YAML::Node& n, const std::string& what, bool positive) {
    double value = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, value) || !std::isfinite(value))
      fail(n, what + " must be a number");
    if (positive && !(value > 0)) fail(n, what + " must be positive");
    return value;
  }

  // Sizes of things a tabletop camera can see and the renderer can draw in float.
  void check_size(const YAML::Node& n, const std::string& what, double metres) {
    if (metres < kSmallest || metres > kLargest)
      fail(n, what + " must be between 1 mm and 10 m (it is " + std::to_string(metres) + " m)");
  }
  static constexpr double kSmallest = 0.001, kLargest = 10.0;

  std::vector<double> numbers(const YAML::Node& n, const std::string& what, std::size_t count,
                              bool positive) {
    if (!n.IsSequence() || (count > 0 && n.size() != count) || n.size() == 0)
      fail(n, what + " must be a list of " + (count > 0 ? std::to_string(count) + " " : "") +
                  "numbers");
    std::vector<double> values;
    for (const YAML::Node& v : n) values.push_back(number(v, what, positive));
    return values;
  }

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
    if (const YAML::Node box = n["box"]) {
      const std::vector<double> e = numbers(box, "box", 3, true);
      for (double x : e) check_size(box, "box", x);
      m.extents = Eigen::Vector3d(e[0], e[1], e[2]);
      m.mesh = std::make_shared<const TriangleMesh>(make_box(m.extents));
      if (m.shape.empty()) m.shape = "box";
    } else if (const YAML::Node c = n["cylinder"]) {
      if (!c.IsMap()) fail(c, "cylinder must be {radius: R, height: H}");
      only_keys(c, {"radius", "height"}, "a cylinder");
      if (!c["radius"] || !c["height"]) fail(c, "cylinder needs radius and height");
      const double r = number(c["radius"], "radius", true), h = number(c["height"], "height", true);
      check_size(c["radius"], "radius", r);
      check_size(c["height"], "height", h);
      m.extents = Eigen::Vector3d(2 * r, 2 * r, h);
      m.mesh = std::make_shared<const TriangleMesh>(make_cylinder(r, h));
      if (m.shape.empty()) m.shape = "cylinder";
    } else {
      const YAML::Node mesh = n["mesh"];
      if (!mesh.IsScalar()) fail(mesh, "mesh must be a file name");
      std::filesystem::path file(mesh.as<std::string>());
      if (file.is_relative()) file = std::filesystem::path(path_).parent_path() / file;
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
    if (const YAML::Node rgb = n["rgb"]) {
      const std::vector<double> c = numbers(rgb, "rgb", 3, false);
      for (double v : c)
        if (v < 0 || v > 255 || v != std::floor(v)) fail(rgb, "rgb values must be whole, 0..255");
      m.rgb = Rgb{static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
                  static_cast<std::uint8_t>(c[2])};
    }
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
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path_, ec))
      throw PerceptionError(path_, "is not a regular file");
    if (const auto size = std::filesystem::file_size(path_, ec); !ec && size > kMostModelFileBytes)
      throw PerceptionError(path_, std::to_string(size) + " bytes, more than a model file's " +
                                       std::to_string(kMostModelFileBytes));
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw PerceptionError(path_, "cannot read it");
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw PerceptionError(path_, "cannot read it");
    // Names become symbols of facts: what yaml-cpp would misread is refused first.
    if (!rules::check_yaml_text(path_, text, diagnostics_)) refuse(std::move(text));
    ModelFile file;
    try {
      entry([&] { file = entries(YAML::Load(text)); });  // the file's own structure
    } catch (const YAML::Exception& e) {
      // What the checks do not foresee (YAML syntax, a key that is not a word) still says
      // where.
      diagnostics_.error({path_, e.mark.line + 1, e.mark.column + 1}, e.msg);
    }
    if (diagnostics_.has_errors()) refuse(std::move(text));
    file.meshes = meshes_;
    return file;
  }

 private:
  [[noreturn]] void refuse(std::string text) {
    rules::SourceTexts sources;
    sources.add(path_, std::move(text));
    diagnostics_.sort();
    throw PerceptionError(path_, diagnostics_, std::move(sources));
  }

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

  std::string path_;
  rules::Diagnostics diagnostics_;
  std::vector<std::string> meshes_;
  static constexpr std::size_t kMostRenders = 20000;
};

}  // namespace

ModelFile read_model_file(const std::string& path) { return Reader(path).read(); }

}  // namespace scenekb::perception
