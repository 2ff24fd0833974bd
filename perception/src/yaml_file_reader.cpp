#include "yaml_file_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "scenekb/perception/errors.h"
#include "scenekb/rules/yaml_text.h"

namespace scenekb::perception::detail {

void YamlFileReader::fail(const YAML::Node& at, const std::string& message) {
  const YAML::Mark m = at.Mark();
  diagnostics_.error({path_, m.line + 1, m.column + 1}, message);
  throw Abandon{};
}

void YamlFileReader::load(std::uintmax_t max_bytes, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec))
    throw PerceptionError(path_, "is not a regular file");
  if (const auto size = std::filesystem::file_size(path_, ec); !ec && size > max_bytes)
    throw PerceptionError(path_, std::to_string(size) + " bytes, more than " + what + " " +
                                     std::to_string(max_bytes));
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw PerceptionError(path_, "cannot read it");
  text_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw PerceptionError(path_, "cannot read it");
  // Names become symbols of facts: what yaml-cpp would misread is refused first.
  if (!rules::check_yaml_text(path_, text_, diagnostics_)) finish();
}

void YamlFileReader::record(const YAML::Exception& e) {
  // What the checks do not foresee (YAML syntax, a key that is not a word) still says where.
  diagnostics_.error({path_, e.mark.line + 1, e.mark.column + 1}, e.msg);
}

void YamlFileReader::finish() {
  if (!diagnostics_.has_errors()) return;
  rules::SourceTexts sources;
  sources.add(path_, std::move(text_));
  diagnostics_.sort();
  throw PerceptionError(path_, diagnostics_, std::move(sources));
}

void YamlFileReader::only_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                               const std::string& what) {
  std::set<std::string> seen;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) fail(entry.first, "a key must be a word, in " + what);
    const std::string key = entry.first.as<std::string>();
    if (allowed.count(key) == 0) fail(entry.first, "unknown key '" + key + "' in " += what);
    if (!seen.insert(key).second) fail(entry.first, "a second '" + key + "' in " += what);
  }
}

std::string YamlFileReader::text(const YAML::Node& map, const char* key, bool required) {
  const YAML::Node n = map[key];
  if (!n) {
    if (required) fail(map, std::string("missing '") + key + "'");
    return {};
  }
  if (!n.IsScalar()) fail(n, std::string("'") + key + "' must be a word");
  return n.as<std::string>();
}

double YamlFileReader::number(const YAML::Node& n, const std::string& what, bool positive) {
  double value = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, value) || !std::isfinite(value))
    fail(n, what + " must be a number");
  if (positive && !(value > 0)) fail(n, what + " must be positive");
  return value;
}

std::vector<double> YamlFileReader::numbers(const YAML::Node& n, const std::string& what,
                                            std::size_t count, bool positive) {
  if (!n.IsSequence() || (count > 0 && n.size() != count) || n.size() == 0)
    fail(n,
         what + " must be a list of " + (count > 0 ? std::to_string(count) + " " : "") + "numbers");
  std::vector<double> values;
  values.reserve(n.size());
  for (const YAML::Node& v : n) values.push_back(number(v, what, positive));
  return values;
}

void YamlFileReader::check_size(const YAML::Node& n, const std::string& what, double metres) {
  constexpr double kSmallest = 0.001, kLargest = 10.0;
  if (metres < kSmallest || metres > kLargest)
    fail(n, what + " must be between 1 mm and 10 m (it is " + std::to_string(metres) + " m)");
}

std::optional<YamlFileReader::Shape> YamlFileReader::box_or_cylinder(const YAML::Node& map) {
  if (const YAML::Node box = map["box"]) {
    const std::vector<double> e = numbers(box, "box", 3, true);
    for (double x : e) check_size(box, "box", x);
    const Eigen::Vector3d extents(e[0], e[1], e[2]);
    return Shape{"box", extents, std::make_shared<const TriangleMesh>(make_box(extents))};
  }
  if (const YAML::Node c = map["cylinder"]) {
    if (!c.IsMap()) fail(c, "cylinder must be {radius: R, height: H}");
    only_keys(c, {"radius", "height"}, "a cylinder");
    if (!c["radius"] || !c["height"]) fail(c, "cylinder needs radius and height");
    const double r = number(c["radius"], "radius", true), h = number(c["height"], "height", true);
    check_size(c["radius"], "radius", r);
    check_size(c["height"], "height", h);
    return Shape{"cylinder", Eigen::Vector3d(2 * r, 2 * r, h),
                 std::make_shared<const TriangleMesh>(make_cylinder(r, h))};
  }
  return std::nullopt;
}

Rgb YamlFileReader::rgb(const YAML::Node& n) {
  const std::vector<double> c = numbers(n, "rgb", 3, false);
  for (double v : c)
    if (v < 0 || v > 255 || v != std::floor(v)) fail(n, "rgb values must be whole, 0..255");
  return Rgb{static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
             static_cast<std::uint8_t>(c[2])};
}

}  // namespace scenekb::perception::detail
