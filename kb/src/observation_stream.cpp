// The JSON-lines observation stream, read with nlohmann/json (one document per line). Every
// field is checked before anything of the line is used: a line is taken whole or not at all.
#include "scenekb/kb/observation_stream.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <istream>
#include <stdexcept>

namespace scenekb::kb {

namespace {

using Json = nlohmann::json;

// A problem with one field: where it is is the line (nlohmann's DOM keeps no positions).
struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const Json& field(const Json& object, const char* name, const std::string& where) {
  auto it = object.find(name);
  if (it == object.end()) throw Malformed(where + " has no \"" + name + "\"");
  return *it;
}

double number(const Json& v, const std::string& what) {
  if (!v.is_number()) throw Malformed(what + " must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Malformed(what + " must be a finite number");
  return d;
}

template <int N>
Eigen::Matrix<double, N, 1> numbers(const Json& v, const std::string& what) {
  if (!v.is_array() || v.size() != N) {
    throw Malformed{what + " must be a list of " + std::to_string(N) + " numbers"};
  }
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = number(v[static_cast<std::size_t>(i)], what);
  return out;
}

Eigen::Quaterniond orientation(const Json& object, const std::string& where) {
  const Eigen::Vector4d q = numbers<4>(field(object, "orientation", where), where + " orientation");
  const Eigen::Quaterniond out(q[0], q[1], q[2], q[3]);
  const double norm = out.norm();
  if (!std::isfinite(norm)) throw Malformed(where + " orientation is too large to normalise");
  if (!(norm > 1e-9)) throw Malformed(where + " orientation is a zero quaternion");
  return out.normalized();
}

Eigen::Vector3d extents(const Json& object, const std::string& where) {
  Eigen::Vector3d e = numbers<3>(field(object, "extents", where), where + " extents");
  if (e.minCoeff() < 0) throw Malformed(where + " extents cannot be negative");
  return e;
}

std::string text(const Json& object, const char* name, const std::string& where,
                 std::optional<std::string> fallback = std::nullopt) {
  auto it = object.find(name);
  if (it == object.end()) {
    if (fallback) return *fallback;
    throw Malformed(where + " has no \"" + name + "\"");
  }
  if (!it->is_string() || it->get_ref<const std::string&>().empty()) {
    throw Malformed(where + " \"" + name + "\" must be a non-empty string");
  }
  return it->get<std::string>();
}

void require_object(const Json& v, const std::string& what) {
  if (!v.is_object()) throw Malformed(what + " must be an object {...}");
}

CameraPose camera(const Json& c) {
  CameraPose out;
  out.position = numbers<3>(field(c, "position", "camera"), "camera position");
  out.orientation = orientation(c, "camera");
  if (auto it = c.find("fov_deg"); it != c.end()) {
    const Eigen::Vector2d fov = numbers<2>(*it, "camera fov_deg");
    if (fov.minCoeff() <= 0 || fov.maxCoeff() >= 180) {
      throw Malformed("camera fov_deg must be two angles between 0 and 180 degrees");
    }
    out.horizontal_fov_deg = fov[0];
    out.vertical_fov_deg = fov[1];
  }
  return out;
}

Recognition recognition(const Json& r, const StreamOptions& options) {
  Recognition out;
  out.source = text(r, "source", "recognition");
  if (options.sources.count(out.source) == 0) {
    std::string known;
    for (const std::string& s : options.sources) known += (known.empty() ? "" : ", ") + s;
    throw Malformed("unknown recognition source \"" + out.source + "\" (known: " + known + ")");
  }
  out.type = text(r, "type", "recognition");
  out.color = text(r, "color", "recognition", "unknown");
  out.size = text(r, "size", "recognition", "unknown");
  out.shape = text(r, "shape", "recognition", "unknown");
  out.position = numbers<3>(field(r, "position", "recognition"), "recognition position");
  out.orientation = orientation(r, "recognition");
  out.extents = extents(r, "recognition");
  out.similarity = number(field(r, "similarity", "recognition"), "recognition similarity");
  if (out.similarity < 0 || out.similarity > 1) {
    throw Malformed("recognition similarity must be between 0 and 1");
  }
  return out;
}

Segment segment(const Json& s) {
  Segment out;
  out.centroid = numbers<3>(field(s, "centroid", "segment"), "segment centroid");
  out.orientation = orientation(s, "segment");
  out.extents = extents(s, "segment");
  const Json& points = field(s, "points", "segment");
  const double count = number(points, "segment points");
  if (count < 1 || count != std::floor(count) || count > 1e15) {
    throw Malformed("segment points must be a whole number from 1 to 10^15");
  }
  out.points = static_cast<long>(count);
  out.hsv = numbers<3>(field(s, "hsv", "segment"), "segment hsv");
  return out;
}

}  // namespace

ObservationReader::ObservationReader(StreamOptions options) : options_(std::move(options)) {}

std::optional<Observation> ObservationReader::read_line(std::string_view text, int line,
                                                        std::vector<StreamProblem>& problems) {
  if (text.find_first_not_of(" \t\r") == std::string_view::npos) return std::nullopt;
  Json doc;
  try {
    doc = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 1, column 7: syntax error ..."
    std::string message = e.what();
    if (auto colon = message.find(": ", message.find("column")); colon != std::string::npos) {
      message = message.substr(colon + 2);
    }
    problems.push_back({line, static_cast<int>(e.byte), "not JSON: " + message});
    return std::nullopt;
  } catch (const Json::exception& e) {  // a number beyond a double's range, say
    problems.push_back({line, 0, std::string("not JSON: ") + e.what()});
    return std::nullopt;
  }
  try {
    require_object(doc, "a line");
    Observation out;
    out.t = number(field(doc, "t", "the line"), "t");
    const char* const kinds[] = {"camera", "recognition", "segment", "tick"};
    int found = 0;
    for (const char* kind : kinds) found += doc.contains(kind) ? 1 : 0;
    if (found != 1) {
      throw Malformed(found == 0 ? "no observation: expected one of camera, recognition, "
                                   "segment, tick"
                                 : "more than one observation on one line");
    }
    if (auto c = doc.find("camera"); c != doc.end()) {
      require_object(*c, "camera");
      out.what = camera(*c);
    } else if (auto r = doc.find("recognition"); r != doc.end()) {
      require_object(*r, "recognition");
      out.what = recognition(*r, options_);
    } else if (auto s = doc.find("segment"); s != doc.end()) {
      require_object(*s, "segment");
      out.what = segment(*s);
    } else {
      require_object(doc["tick"], "tick");
      out.what = Tick{};
    }
    if (last_t_ && out.t < *last_t_) {
      throw Malformed("t goes backwards: " + std::to_string(out.t) + " after " +
                      std::to_string(*last_t_));
    }
    last_t_ = out.t;
    return out;
  } catch (const Malformed& e) {
    problems.push_back({line, 0, e.what()});
  } catch (const Json::exception& e) {  // e.g. a number too large for its type
    problems.push_back({line, 0, e.what()});
  }
  return std::nullopt;
}

std::vector<StreamEntry> read_observations(std::istream& in, std::vector<StreamProblem>& problems,
                                           StreamOptions options) {
  ObservationReader reader(std::move(options));
  std::vector<StreamEntry> out;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (auto o = reader.read_line(text, line, problems)) out.push_back({line, std::move(*o)});
  }
  return out;
}

}  // namespace scenekb::kb
