// The JSON-lines observation stream, read and written with nlohmann/json (one document per
// line). Every field is checked before anything of the line is used: a line is taken whole
// or not at all. What a field may hold is observation_problem()'s to say, for the reader, the
// writer and WorldModel::observe alike.
#include "scenekb/kb/observation_stream.h"

#include "scenekb/engine/syntax.h"
#include "scenekb/engine/term.h"

#include <nlohmann/json.hpp>

#include <climits>
#include <cmath>
#include <cstdint>
#include <istream>
#include <stdexcept>

namespace scenekb::kb {

namespace {

using Json = nlohmann::json;

// A problem with one field: where it is is the line (nlohmann's DOM keeps no positions).
struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Text from the stream, fit to quote in a message: control characters escaped (a key's ESC
// would otherwise reach a terminal), and cut short.
std::string printable(const std::string& text) {
  return rules::brief(engine::escape_controls(text));
}

std::string number_text(double d) { return engine::format_term(engine::Term::real(d), {}); }

const Json& field(const Json& object, const char* name, const std::string& where) {
  auto it = object.find(name);
  if (it == object.end()) throw Malformed(where + " has no \"" + name + "\"");
  return *it;
}

double number(const Json& v, const std::string& what) {
  if (!v.is_number()) throw Malformed(what + " must be a number");
  return v.get<double>();
}

template <int kCount>
Eigen::Matrix<double, kCount, 1> numbers(const Json& v, const std::string& what) {
  if (!v.is_array() || v.size() != kCount) {
    throw Malformed{what + " must be a list of " + std::to_string(kCount) + " numbers"};
  }
  Eigen::Matrix<double, kCount, 1> out;
  for (int i = 0; i < kCount; ++i) out[i] = number(v[static_cast<std::size_t>(i)], what);
  return out;
}

// A quaternion off unit length by more than rounding is normalised; one within it is kept as
// written, so that what write_observation() wrote reads back bit for bit.
Eigen::Quaterniond orientation(const Json& object, const std::string& where) {
  const Eigen::Vector4d q = numbers<4>(field(object, "orientation", where), where + " orientation");
  Eigen::Quaterniond out(q[0], q[1], q[2], q[3]);
  const double norm = out.norm();
  if (!std::isfinite(norm) || !(norm > 1e-9) || std::abs(norm - 1) <= 1e-12) return out;
  return out.normalized();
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
    out.horizontal_fov_deg = fov[0];
    out.vertical_fov_deg = fov[1];
  }
  return out;
}

Recognition recognition(const Json& r, const StreamOptions& options) {
  Recognition out;
  out.source = text(r, "source", "recognition");
  if (!options.sources.empty() && options.sources.count(out.source) == 0) {
    std::string known;
    for (const std::string& s : options.sources) known += (known.empty() ? "" : ", ") + s;
    throw Malformed("unknown recognition source \"" + printable(out.source) +
                    "\" (known: " + known + ")");
  }
  out.type = text(r, "type", "recognition");
  out.color = text(r, "color", "recognition", "unknown");
  out.size = text(r, "size", "recognition", "unknown");
  out.shape = text(r, "shape", "recognition", "unknown");
  out.position = numbers<3>(field(r, "position", "recognition"), "recognition position");
  out.orientation = orientation(r, "recognition");
  out.extents = numbers<3>(field(r, "extents", "recognition"), "recognition extents");
  out.similarity = number(field(r, "similarity", "recognition"), "recognition similarity");
  return out;
}

Segment segment(const Json& s) {
  Segment out;
  out.source = text(s, "source", "segment", "");
  out.centroid = numbers<3>(field(s, "centroid", "segment"), "segment centroid");
  out.orientation = orientation(s, "segment");
  out.extents = numbers<3>(field(s, "extents", "segment"), "segment extents");
  const Json& points = field(s, "points", "segment");
  const double count = number(points, "segment points");
  if (count < 1 || count != std::floor(count) || count > 1e15) {
    throw Malformed("segment points must be a whole number from 1 to 10^15");
  }
  out.points = static_cast<long>(count);
  out.hsv = numbers<3>(field(s, "hsv", "segment"), "segment hsv");
  return out;
}

// JSON lets an object name a key twice, and nlohmann keeps the last: a line that says two
// things of one field is refused instead of read as one of them.
struct DuplicateKey {
  std::string key;
};

Json parse_without_duplicates(std::string_view text) {
  std::vector<std::vector<std::string>> keys;  // of each object open, innermost last
  const Json::parser_callback_t callback = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        keys.pop_back();
        break;
      case Json::parse_event_t::key: {
        std::vector<std::string>& seen = keys.back();
        const std::string& key = parsed.get_ref<const std::string&>();
        for (const std::string& k : seen)
          if (k == key) throw DuplicateKey{key};
        seen.push_back(key);
        break;
      }
      default:
        break;
    }
    return true;
  };
  return Json::parse(text.begin(), text.end(), callback);
}

Json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Json quaternion_json(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace

engine::OptionProblems StreamOptions::validate() const {
  engine::OptionProblems p;
  if (max_line_bytes < 1) p.push_back({"max_line_bytes", "must be at least 1"});
  if (file.empty()) p.push_back({"file", "must name the stream"});
  return p;
}

ObservationReader::ObservationReader(StreamOptions options) : options_(std::move(options)) {
  engine::require_valid_options("StreamOptions", options_.validate());
}

std::optional<Observation> ObservationReader::read_line(std::string_view text, int line,
                                                        rules::Diagnostics& diagnostics) {
  const auto report = [&](int column, const std::string& message) {
    diagnostics.error({options_.file, line, std::max(column, 1)}, message);
  };
  if (text.find_first_not_of(" \t\r") == std::string_view::npos) return std::nullopt;
  if (text.size() > options_.max_line_bytes) {
    report(1,
           "a line longer than the limit of " + std::to_string(options_.max_line_bytes) + " bytes");
    return std::nullopt;
  }
  // JSON allows no raw control character but tab (and CR, LF, which end a line): nlohmann's
  // parser takes a NUL for the end of the text, and would read half a line as a whole one.
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x20 && b != '\t' && !(b == '\r' && i + 1 == text.size())) {
      static constexpr char kHex[] = "0123456789abcdef";
      report(static_cast<int>(i) + 1, std::string("a control character (0x") + kHex[b >> 4U] +
                                          kHex[b & 0xFU] +
                                          ") in the line: JSON writes it escaped, inside a string");
      return std::nullopt;
    }
  }
  Json doc;
  try {
    doc = parse_without_duplicates(text);
  } catch (const DuplicateKey& e) {
    report(1, "the key \"" + printable(e.key) + "\" is given twice in one object");
    return std::nullopt;
  } catch (const Json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 1, column 7: syntax error ..."
    std::string message = e.what();
    if (auto colon = message.find(": ", message.find("column")); colon != std::string::npos) {
      message = message.substr(colon + 2);
    }
    report(static_cast<int>(std::min<std::size_t>(e.byte, text.size())), "not JSON: " + message);
    return std::nullopt;
  } catch (const Json::exception& e) {  // a number beyond a double's range, say
    report(1, std::string("not JSON: ") + e.what());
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
    if (std::string problem = observation_problem(out); !problem.empty()) throw Malformed(problem);
    if (last_t_ && out.t < *last_t_) {
      throw Malformed("t goes backwards: " + number_text(out.t) + " after " +
                      number_text(*last_t_));
    }
    last_t_ = out.t;
    return out;
  } catch (const Malformed& e) {
    report(1, e.what());
  } catch (const Json::exception& e) {  // e.g. a number too large for its type
    report(1, e.what());
  }
  return std::nullopt;
}

LineRead read_bounded_line(std::istream& in, std::string& text, std::size_t max_bytes,
                           std::uint64_t& budget) {
  text.clear();
  bool any = false, too_long = false;
  std::streambuf* buffer = in.rdbuf();
  for (;;) {
    if (budget == 0) return LineRead::kBudgetSpent;
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      break;
    }
    --budget;
    any = true;
    if (c == '\n') break;
    if (text.size() < max_bytes) {
      text.push_back(static_cast<char>(c));
    } else {
      too_long = true;
    }
  }
  if (!any) return LineRead::kEnd;
  if (too_long) {
    text.clear();
    return LineRead::kTooLong;
  }
  return LineRead::kLine;
}

StreamReader::StreamReader(std::istream& in, StreamOptions options, std::uint64_t max_bytes)
    : in_(in), reader_(std::move(options)), max_bytes_(max_bytes), budget_(max_bytes) {}

std::optional<StreamEntry> StreamReader::next(rules::Diagnostics& diagnostics) {
  const StreamOptions& options = reader_.options();
  const auto cut = [&](std::string message) {
    rules::Diagnostic d;
    d.location = {options.file, line_, 1};
    d.message = std::move(message);
    cut_short_ = std::move(d);
    done_ = true;
  };
  std::string text;
  while (!done_) {
    if (line_ == INT_MAX) {
      cut("more than " + std::to_string(INT_MAX) + " lines: the rest is not read");
      break;
    }
    ++line_;
    const LineRead r = read_bounded_line(in_, text, options.max_line_bytes, budget_);
    if (r == LineRead::kEnd) {
      done_ = true;
    } else if (r == LineRead::kBudgetSpent) {
      cut("more than " + std::to_string(max_bytes_) + " bytes: the rest is not read");
    } else if (r == LineRead::kTooLong) {
      diagnostics.error(
          {options.file, line_, 1},
          "a line longer than the limit of " + std::to_string(options.max_line_bytes) + " bytes");
    } else if (std::optional<Observation> o = reader_.read_line(text, line_, diagnostics)) {
      return StreamEntry{line_, std::move(*o)};
    }
  }
  return std::nullopt;
}

std::vector<StreamEntry> read_observations(std::istream& in, rules::Diagnostics& diagnostics,
                                           const StreamOptions& options) {
  StreamReader reader(in, options);
  std::vector<StreamEntry> out;
  while (std::optional<StreamEntry> e = reader.next(diagnostics)) out.push_back(std::move(*e));
  if (reader.cut_short()) diagnostics.add(*reader.cut_short());
  return out;
}

std::string write_observation(const Observation& observation) {
  if (std::string problem = observation_problem(observation); !problem.empty())
    throw std::invalid_argument("write_observation: " + problem);
  nlohmann::ordered_json line;
  line["t"] = observation.t;
  if (const auto* c = std::get_if<CameraPose>(&observation.what)) {
    nlohmann::ordered_json j;
    j["position"] = vector_json(c->position);
    j["orientation"] = quaternion_json(c->orientation);
    if (c->horizontal_fov_deg.has_value() != c->vertical_fov_deg.has_value())
      throw std::invalid_argument(
          "write_observation: a camera with one field of view but not the other (the stream "
          "gives both or neither)");
    if (c->horizontal_fov_deg) j["fov_deg"] = {*c->horizontal_fov_deg, *c->vertical_fov_deg};
    line["camera"] = std::move(j);
  } else if (const auto* r = std::get_if<Recognition>(&observation.what)) {
    nlohmann::ordered_json j;
    j["source"] = r->source;
    j["type"] = r->type;
    j["color"] = r->color;
    j["size"] = r->size;
    j["shape"] = r->shape;
    j["position"] = vector_json(r->position);
    j["orientation"] = quaternion_json(r->orientation);
    j["extents"] = vector_json(r->extents);
    j["similarity"] = r->similarity;
    line["recognition"] = std::move(j);
  } else if (const auto* s = std::get_if<Segment>(&observation.what)) {
    nlohmann::ordered_json j;
    if (!s->source.empty()) j["source"] = s->source;
    j["centroid"] = vector_json(s->centroid);
    j["orientation"] = quaternion_json(s->orientation);
    j["extents"] = vector_json(s->extents);
    j["points"] = s->points;
    j["hsv"] = vector_json(s->hsv);
    line["segment"] = std::move(j);
  } else {
    line["tick"] = nlohmann::ordered_json::object();
  }
  try {
    return line.dump();
  } catch (const nlohmann::ordered_json::type_error& e) {  // 316: a string that is not UTF-8
    throw std::invalid_argument(std::string("write_observation: text that is not UTF-8 (") +
                                e.what() + ")");
  }
}

}  // namespace scenekb::kb
