// What every YAML file perception reads (model files, scenarios) needs: the file read whole
// within a size bound, the text checked before yaml-cpp sees it, and a mistake recorded at
// its line and column, ending only the entry it is in, so that every mistake of a file is
// reported at once (docs/architecture.md, one way to report bad input).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenekb/perception/mesh.h"
#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/rules/diagnostics.h"

namespace scenekb::perception::detail {

class YamlFileReader {
 public:
  explicit YamlFileReader(std::string path) : path_(std::move(path)) {}

  /// Records the mistake at `at` and abandons the entry.
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message);

  /// Runs `read` for one entry: a mistake in it, recorded by fail(), ends only that entry.
  template <class Read>
  static void entry(Read&& read) {
    try {
      std::forward<Read>(read)();
    } catch (const Abandon&) {  // NOLINT(bugprone-empty-catch): fail() recorded the mistake
    }
  }

  /// The file's text checked and parsed, then `read` run on its root as one entry; a YAML
  /// error (syntax, a conversion) is recorded where it is. Then throws PerceptionError with
  /// every mistake recorded, if there is one.
  /// @throws PerceptionError also for a file that is not a regular file, is larger than
  /// `max_bytes` (`what` names the kind of file) or cannot be read.
  template <class Read>
  void read_root(std::uintmax_t max_bytes, const std::string& what, Read&& read) {
    load(max_bytes, what);
    try {
      entry([&] { std::forward<Read>(read)(YAML::Load(text_)); });
    } catch (const YAML::Exception& e) {
      record(e);
    }
    finish();
  }

  /// yaml-cpp keeps the first of two equal keys and drops the second without a word: both
  /// are refused, and so is a key not in `allowed`.
  void only_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                 const std::string& what);
  /// The word at `key` of `map`; empty when it is absent and not `required`.
  std::string text(const YAML::Node& map, const char* key, bool required);
  /// A finite number (a positive one if `positive`).
  double number(const YAML::Node& n, const std::string& what, bool positive);
  /// A list of `count` numbers (of at least one if `count` is 0).
  std::vector<double> numbers(const YAML::Node& n, const std::string& what, std::size_t count,
                              bool positive);

  /// A size a tabletop camera can see and the renderer can draw in float: 1 mm..10 m.
  void check_size(const YAML::Node& n, const std::string& what, double metres);

  /// The shape `map` gives by `box: [x, y, z]` or `cylinder: {radius, height}`, if either.
  struct Shape {
    std::string name;  // "box" or "cylinder"
    Eigen::Vector3d extents;
    std::shared_ptr<const TriangleMesh> mesh;
  };
  std::optional<Shape> box_or_cylinder(const YAML::Node& map);
  /// `[r, g, b]`, each a whole 0..255.
  Rgb rgb(const YAML::Node& n);

  [[nodiscard]] const std::string& path() const { return path_; }
  rules::Diagnostics& diagnostics() { return diagnostics_; }

 private:
  struct Abandon {};
  void load(std::uintmax_t max_bytes, const std::string& what);
  void record(const YAML::Exception& e);
  void finish();

  std::string path_;
  std::string text_;
  rules::Diagnostics diagnostics_;
};

}  // namespace scenekb::perception::detail
