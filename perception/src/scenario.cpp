#include "scenekb/perception/scenario.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "scenekb/perception/errors.h"
#include "yaml_file_reader.h"

namespace scenekb::perception {

namespace {

constexpr std::uintmax_t kMostScenarioBytes = std::uintmax_t{16} << 20;
constexpr double kMostFrames = 1e6;      // a day's frames at 30 Hz is 2.6 million: refused
constexpr double kLastStepMargin = 3.0;  // seconds after the last step, when no end is given

class Reader : public detail::YamlFileReader {
 public:
  using YamlFileReader::YamlFileReader;

  Scenario read() {
    Scenario s;
    s.path = path();
    read_root(kMostScenarioBytes, "a scenario's",
              [&](const YAML::Node& root) { scenario(root, s); });
    return s;
  }

 private:
  std::string beside(const std::string& file) const {
    const std::filesystem::path p(file);
    return (p.is_relative() ? std::filesystem::path(path()).parent_path() / p : p).string();
  }

  // A file the scenario names, resolved beside it.
  std::string file(const YAML::Node& map, const char* key) {
    const std::string named = text(map, key, false);
    if (named.empty()) return {};
    const std::string resolved = beside(named);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(resolved, ec))
      fail(map[key], std::string(key) + ": " + resolved + " is not a regular file");
    return resolved;
  }

  double within(const YAML::Node& n, const std::string& what, double low, double high) {
    const double v = number(n, what, false);
    if (v < low || v > high)
      fail(n, what + " must be within " + number_text(low) + ".." + number_text(high));
    return v;
  }
  static std::string number_text(double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
    return s;
  }

  Eigen::Vector3d position(const YAML::Node& n) {
    const std::vector<double> p = numbers(n, "position", 3, false);
    for (int i = 0; i < 2; ++i)
      if (std::abs(p[i]) > 10)
        fail(n, "a position's x and y must be within 10 m of the table's centre");
    if (p[2] < 0 || p[2] > 10)
      fail(n, "a position's z must be within 0..10 m (the table top is 0)");
    return {p[0], p[1], p[2]};
  }

  void head(const YAML::Node& n, Head& h, const std::string& what) {
    if (!n.IsMap() || n.size() == 0)
      fail(n, what + " must be a map of position, pan_deg, tilt_deg");
    only_keys(n, {"position", "pan_deg", "tilt_deg"}, what);
    if (const YAML::Node p = n["position"]) {
      const std::vector<double> v = numbers(p, "the head's position", 3, false);
      for (double x : v)
        if (std::abs(x) > 10) fail(p, "the head's position must be within 10 m of the table");
      h.position = {v[0], v[1], v[2]};
    }
    if (const YAML::Node p = n["pan_deg"]) h.pan_deg = within(p, "pan_deg", -180, 180);
    if (const YAML::Node t = n["tilt_deg"]) h.tilt_deg = within(t, "tilt_deg", -90, 90);
  }

  void render(const YAML::Node& n, RenderOptions& r) {
    if (!n.IsMap()) fail(n, "render must be a map");
    only_keys(n, {"noise_scale", "illumination", "color_noise"}, "render");
    if (const YAML::Node v = n["noise_scale"]) r.noise_scale = within(v, "noise_scale", 0, 100);
    if (const YAML::Node v = n["illumination"]) r.illumination = within(v, "illumination", 0, 10);
    if (const YAML::Node v = n["color_noise"]) r.color_noise = within(v, "color_noise", 0, 255);
  }

  ScenarioObject object(const YAML::Node& n, const std::string& name, const Scenario& s) {
    ScenarioObject o;
    o.name = name;
    std::optional<Shape> shape = box_or_cylinder(n);
    const bool has_model = static_cast<bool>(n["model"]);
    if (has_model == shape.has_value())
      fail(n, "place '" + name + "' needs exactly one of model, box, cylinder");
    if (shape) {
      if (!n["rgb"]) fail(n, "place '" + name + "' gives its own shape and needs rgb");
      o.mesh = std::move(shape->mesh);
      o.extents = shape->extents;
      o.color = rgb(n["rgb"]);
      return o;
    }
    if (n["rgb"]) fail(n["rgb"], "rgb goes with a shape of the object's own, not a model");
    o.model = text(n, "model", true);
    if (s.models_path.empty())
      fail(n["model"], "a model is named, but the scenario names no model file");
    for (const ObjectModel& m : s.models.models) {
      if (m.name != o.model) continue;
      o.mesh = m.mesh;
      o.extents = m.extents;
      o.color = m.rgb;
      return o;
    }
    fail(n["model"], "the model file " + s.models_path + " has no model '" + o.model + "'");
  }

  // One step: its time and exactly one action, checked against what is on the table.
  void step(const YAML::Node& n, Scenario& s, std::map<std::string, bool>& on_table, Head& h,
            double& last_t) {
    if (!n.IsMap()) fail(n, "a step must be a map of t and one action");
    only_keys(n, {"t", "place", "remove", "move", "head", "light"}, "a step");
    if (!n["t"]) fail(n, "a step needs its time, t");
    ScenarioStep st;
    st.at = {path(), n.Mark().line + 1, n.Mark().column + 1};
    st.t = number(n["t"], "t", false);
    if (st.t < 0) fail(n["t"], "t must not be negative");
    if (st.t < last_t)
      fail(n["t"], "the steps must be in time order: t " + number_text(st.t) + " comes after " +
                       number_text(last_t));
    if (n.size() != 2) fail(n, "a step needs exactly one of place, remove, move, head, light");
    auto present = [&](const YAML::Node& at, const std::string& name) {
      const auto it = on_table.find(name);
      if (it == on_table.end() || !it->second)
        fail(at, "'" + name + "' is not on the table at t " + number_text(st.t));
    };
    if (const YAML::Node p = n["place"]) {
      if (!p.IsMap()) fail(p, "place must be a map");
      only_keys(p, {"name", "model", "box", "cylinder", "rgb", "position", "yaw_deg"}, "place");
      Place place;
      const std::string name = text(p, "name", true);
      if (name.empty()) fail(p["name"], "a placed object's name must not be empty");
      if (on_table[name]) fail(p["name"], "'" + name + "' is on the table already");
      place.object = object(p, name, s);
      if (!p["position"]) fail(p, "missing 'position'");
      place.position = position(p["position"]);
      if (const YAML::Node y = p["yaw_deg"]) place.yaw_deg = within(y, "yaw_deg", -360, 360);
      on_table[name] = true;
      st.what = std::move(place);
    } else if (const YAML::Node r = n["remove"]) {
      if (!r.IsScalar()) fail(r, "remove names an object");
      const std::string name = r.as<std::string>();
      present(r, name);
      on_table[name] = false;
      st.what = Remove{name};
    } else if (const YAML::Node m = n["move"]) {
      if (!m.IsMap()) fail(m, "move must be a map");
      only_keys(m, {"name", "position", "yaw_deg"}, "move");
      Move move;
      move.name = text(m, "name", true);
      present(m["name"], move.name);
      if (!m["position"]) fail(m, "missing 'position'");
      move.position = position(m["position"]);
      if (const YAML::Node y = m["yaw_deg"]) move.yaw_deg = within(y, "yaw_deg", -360, 360);
      st.what = std::move(move);
    } else if (const YAML::Node hd = n["head"]) {
      head(hd, h, "head");
      st.what = TurnHead{h};
    } else {
      const YAML::Node l = n["light"];
      if (!l.IsMap()) fail(l, "light must be a map");
      only_keys(l, {"illumination"}, "light");
      if (!l["illumination"]) fail(l, "missing 'illumination'");
      st.what = Light{within(l["illumination"], "illumination", 0, 10)};
    }
    last_t = st.t;
    s.steps.push_back(std::move(st));
  }

  void scenario(const YAML::Node& root, Scenario& s) {
    if (!root.IsMap()) fail(root, "a scenario must be a map with 'version' and 'steps'");
    only_keys(root,
              {"version", "models", "rules", "camera", "render", "seed", "rate_hz", "end", "steps"},
              "the scenario");
    if (!root["version"] || !root["version"].IsScalar() || root["version"].as<std::string>() != "1")
      fail(root, "missing 'version: 1' at the top of the scenario");
    entry([&] { s.models_path = file(root, "models"); });
    if (!s.models_path.empty()) {
      try {
        s.models = read_model_file(s.models_path);
      } catch (const PerceptionError& e) {
        for (const rules::Diagnostic& d : e.diagnostics().all()) diagnostics().add(d);
        entry([&] { fail(root["models"], "the model file cannot be used"); });
      }
    }
    entry([&] { s.rules_path = file(root, "rules"); });
    if (const YAML::Node c = root["camera"]) entry([&] { head(c, s.camera, "camera"); });
    if (const YAML::Node r = root["render"]) entry([&] { render(r, s.render); });
    if (const YAML::Node v = root["seed"]) {
      entry([&] {
        const double seed = within(v, "seed", 0, 9007199254740992.0);  // 2^53: exact in a double
        if (seed != std::floor(seed)) fail(v, "seed must be a whole number");
        s.seed = static_cast<std::uint64_t>(seed);
      });
    }
    s.render.seed = s.seed;
    if (const YAML::Node v = root["rate_hz"]) {
      entry([&] {
        s.rate_hz = number(v, "rate_hz", true);
        if (s.rate_hz > 1000) fail(v, "rate_hz must be within 0..1000");
      });
    }
    const YAML::Node list = root["steps"];
    if (!list || !list.IsSequence() || list.size() == 0)
      fail(root, "'steps' must be a non-empty list");
    std::map<std::string, bool> on_table;
    Head h = s.camera;
    double last_t = 0;
    for (const YAML::Node& n : list) entry([&] { step(n, s, on_table, h, last_t); });
    s.end = last_t + kLastStepMargin;
    if (const YAML::Node e = root["end"]) {
      s.end = number(e, "end", false);
      if (s.end < last_t)
        fail(e, "end " + number_text(s.end) + " comes before the last step, at " +
                    number_text(last_t));
    }
    if (s.end * s.rate_hz > kMostFrames)
      fail(root["end"] ? root["end"] : root, "end x rate_hz is more than 1000000 frames");
  }
};

}  // namespace

Scenario read_scenario(const std::string& path) { return Reader(path).read(); }

}  // namespace scenekb::perception
