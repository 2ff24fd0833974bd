// SceneState: read from the model, written and read as JSON, exported as PDDL and ASP.
#include "scenekb/kb/state.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "scenekb/kb/json_export.h"
#include "world_model_state.h"

namespace scenekb::kb {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kSchema = "scenekb.state";

// The first arguments (symbols) of the IN facts of `name`/`arity`, sorted.
std::vector<std::string> ids_of(const engine::Engine& e, const char* name, int arity) {
  std::vector<std::string> out;
  const std::optional<engine::PredicateId> p = e.find_predicate(name);
  if (!p || e.arity(*p) != arity) return out;
  for (engine::FactId f : e.facts(*p)) {
    const engine::Term t = e.atom(f).args[0];
    if (t.is_symbol()) out.push_back(e.symbols().name(t.as_symbol()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Reading a document: every error names the field by its path.
class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw StateFormatError(engine::SourceLocation{name_, 0, 0}, path + ": " + what);
  }
  const Json& field(const Json& j, const char* key, const std::string& path) const {
    if (!j.is_object()) fail(path, "expected an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(path, std::string("missing field '") + key + "'");
    return *it;
  }
  double number(const Json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "not a finite number");
    return v;
  }
  std::optional<double> optional_number(const Json& j, const std::string& path) const {
    if (j.is_null()) return std::nullopt;
    return number(j, path);
  }
  std::string text(const Json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string");
    return j.get<std::string>();
  }
  bool boolean(const Json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "expected true or false");
    return j.get<bool>();
  }
  std::vector<double> numbers(const Json& j, std::size_t n, const std::string& path) const {
    if (!j.is_array() || j.size() != n) fail(path, "expected " + std::to_string(n) + " numbers");
    std::vector<double> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      out.push_back(number(j[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<std::string> texts(const Json& j, const std::string& path) const {
    if (!j.is_array()) fail(path, "expected an array of strings");
    std::vector<std::string> out;
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i)
      out.push_back(text(j[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }
  engine::Constant constant(const Json& j, const std::string& path) const {
    if (j.is_string()) return engine::Constant::symbol(j.get<std::string>());
    if (j.is_number_integer()) return engine::Constant(j.get<std::int64_t>());
    return engine::Constant(number(j, path));
  }

  ObjectState object(const Json& j, const std::string& path) const {
    ObjectState o;
    o.id = text(field(j, "id", path), path + ".id");
    o.type = text(field(j, "type", path), path + ".type");
    o.color = text(field(j, "color", path), path + ".color");
    o.size = text(field(j, "size", path), path + ".size");
    const auto p = numbers(field(j, "position", path), 3, path + ".position");
    o.position = {p[0], p[1], p[2]};
    const auto q = numbers(field(j, "orientation", path), 4, path + ".orientation");
    if (q[0] == 0 && q[1] == 0 && q[2] == 0 && q[3] == 0)
      fail(path + ".orientation", "a quaternion of zero length");
    o.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    const auto e = numbers(field(j, "extents", path), 3, path + ".extents");
    o.extents = {e[0], e[1], e[2]};
    o.confidence = number(field(j, "confidence", path), path + ".confidence");
    o.last_seen = optional_number(field(j, "last_seen", path), path + ".last_seen");
    o.in_scene = boolean(field(j, "in_scene", path), path + ".in_scene");
    o.in_view = boolean(field(j, "in_view", path), path + ".in_view");
    return o;
  }

 private:
  std::string name_;
};

// A JSON parse error's byte offset as a line and column of the text.
engine::SourceLocation location_of(const std::string& name, std::string_view text,
                                   std::size_t offset) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {name, line, column};
}

bool plain_identifier(const std::string& s, bool lower_first) {
  if (s.empty()) return false;
  const auto first = static_cast<unsigned char>(s[0]);
  if (lower_first ? std::islower(first) == 0 : std::isalpha(first) == 0) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) {
    const auto u = static_cast<unsigned char>(c);
    return std::isalnum(u) != 0 || c == '_' || (!lower_first && c == '-');
  });
}

std::string asp_term(const std::string& s) {
  if (plain_identifier(s, true) && s != "not") return s;
  std::string quoted = "\"";
  for (char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      throw std::invalid_argument("to_asp: '" + rules::brief(s) +
                                  "' has a control character, which an ASP string cannot hold");
    }
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

// One parenthesised formula with balanced parentheses, or an error.
std::string formula_problem(const std::string& goal) {
  std::size_t i = goal.find_first_not_of(" \t\n");
  if (i == std::string::npos || goal[i] != '(') return "the goal must be a formula in parentheses";
  int depth = 0;
  for (; i < goal.size(); ++i) {
    if (goal[i] == '(') ++depth;
    if (goal[i] == ')' && --depth == 0) break;
    if (depth < 0) return "the goal's parentheses are not balanced";
  }
  if (depth != 0) return "the goal's parentheses are not balanced";
  if (goal.find_first_not_of(" \t\n", i + 1) != std::string::npos)
    return "the goal must be one formula (join several with (and ...))";
  return "";
}

std::string pddl_name(const std::string& s) {
  if (!plain_identifier(s, false))
    throw std::invalid_argument("to_pddl: '" + rules::brief(s) +
                                "' is not a PDDL name (a letter, then letters, digits, - or _)");
  return s;
}

}  // namespace

SceneState WorldModel::state() const {
  const State& s = *state_;
  SceneState out;
  out.t = s.engine.now();
  out.objects = objects();
  out.relations = relations();
  out.blocks.clear = ids_of(s.engine, "clear", 1);
  out.blocks.holding = ids_of(s.engine, "holding", 1);
  out.blocks.unsupported = ids_of(s.engine, "unsupported", 1);
  const std::optional<engine::PredicateId> empty = s.engine.find_predicate("handempty");
  out.blocks.handempty = empty && s.engine.arity(*empty) == 0 && !s.engine.facts(*empty).empty();
  return out;
}

bool operator==(const ObjectState& a, const ObjectState& b) {
  return a.id == b.id && a.type == b.type && a.color == b.color && a.size == b.size &&
         a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs() &&
         a.extents == b.extents && a.confidence == b.confidence && a.last_seen == b.last_seen &&
         a.in_scene == b.in_scene && a.in_view == b.in_view;
}

bool operator==(const SceneState& a, const SceneState& b) {
  return a.t == b.t && a.objects == b.objects && a.relations == b.relations && a.blocks == b.blocks;
}

Json to_json(const SceneState& state) {
  Json j;
  j["schema"] = kSchema;
  j["version"] = SceneState::kVersion;
  j["t"] = state.t ? Json(*state.t) : Json(nullptr);
  j["objects"] = Json::array();
  for (const ObjectState& o : state.objects) j["objects"].push_back(object_json(o));
  j["relations"] = Json::array();
  for (const Relation& r : state.relations) j["relations"].push_back(relation_json(r));
  j["blocks"] = {{"clear", state.blocks.clear},
                 {"holding", state.blocks.holding},
                 {"handempty", state.blocks.handempty},
                 {"unsupported", state.blocks.unsupported}};
  return j;
}

std::string to_json_text(const SceneState& state) {
  return to_json(state).dump(-1, ' ', false, Json::error_handler_t::replace);
}

SceneState parse_state(std::string_view text, const std::string& name) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    if (const auto colon = what.rfind(": "); colon != std::string::npos)
      what = what.substr(colon + 2);
    throw StateFormatError(location_of(name, text, e.byte > 0 ? e.byte - 1 : 0),
                           "not JSON: " + what);
  }
  const Reader r(name);
  if (r.text(r.field(j, "schema", "$"), "$.schema") != kSchema)
    r.fail("$.schema", std::string("not a scenekb state (expected \"") + kSchema + "\")");
  const Json& version = r.field(j, "version", "$");
  if (!version.is_number_integer() || version.get<long long>() != SceneState::kVersion)
    r.fail("$.version", "version " + version.dump() + ", but this reader reads version " +
                            std::to_string(SceneState::kVersion));
  SceneState s;
  s.t = r.optional_number(r.field(j, "t", "$"), "$.t");
  const Json& objects = r.field(j, "objects", "$");
  if (!objects.is_array()) r.fail("$.objects", "expected an array");
  for (std::size_t i = 0; i < objects.size(); ++i)
    s.objects.push_back(r.object(objects[i], "$.objects[" + std::to_string(i) + "]"));
  const Json& relations = r.field(j, "relations", "$");
  if (!relations.is_array()) r.fail("$.relations", "expected an array");
  for (std::size_t i = 0; i < relations.size(); ++i) {
    const std::string path = "$.relations[" + std::to_string(i) + "]";
    Relation rel;
    rel.name = r.text(r.field(relations[i], "name", path), path + ".name");
    const Json& args = r.field(relations[i], "args", path);
    if (!args.is_array()) r.fail(path + ".args", "expected an array");
    for (std::size_t k = 0; k < args.size(); ++k)
      rel.args.push_back(r.constant(args[k], path + ".args[" + std::to_string(k) + "]"));
    s.relations.push_back(std::move(rel));
  }
  const Json& blocks = r.field(j, "blocks", "$");
  s.blocks.clear = r.texts(r.field(blocks, "clear", "$.blocks"), "$.blocks.clear");
  s.blocks.holding = r.texts(r.field(blocks, "holding", "$.blocks"), "$.blocks.holding");
  s.blocks.handempty = r.boolean(r.field(blocks, "handempty", "$.blocks"), "$.blocks.handempty");
  s.blocks.unsupported =
      r.texts(r.field(blocks, "unsupported", "$.blocks"), "$.blocks.unsupported");
  return s;
}

std::string pddl_problem_problem(const PddlProblem& problem) {
  if (!plain_identifier(problem.name, false))
    return "'" + rules::brief(problem.name) + "' is not a PDDL name for the problem";
  if (!plain_identifier(problem.domain, false))
    return "'" + rules::brief(problem.domain) + "' is not a PDDL name for the domain";
  if (!problem.goal.empty()) return formula_problem(problem.goal);
  return "";
}

std::string to_pddl(const SceneState& state, const PddlProblem& problem) {
  if (const std::string p = pddl_problem_problem(problem); !p.empty())
    throw std::invalid_argument("to_pddl: " + p);
  std::vector<std::string> objects;
  for (const ObjectState& o : state.objects) {
    const bool held = std::find(state.blocks.holding.begin(), state.blocks.holding.end(), o.id) !=
                      state.blocks.holding.end();
    if (o.in_scene || held) objects.push_back(pddl_name(o.id));
  }
  const auto known = [&](const engine::Constant& c) {
    return c.is_symbol() &&
           std::find(objects.begin(), objects.end(), c.symbol_name()) != objects.end();
  };
  std::string out = "(define (problem " + pddl_name(problem.name) + ")\n  (:domain " +
                    pddl_name(problem.domain) + ")\n  (:objects";
  for (const std::string& o : objects) out += " " + o;
  out += ")\n  (:init";
  for (const Relation& r : state.relations) {
    if (r.name == "on" && r.args.size() == 2 && known(r.args[0]) && known(r.args[1])) {
      out += "\n    (on " + r.args[0].symbol_name() + " " + r.args[1].symbol_name() + ")";
    } else if (r.name == "onTable" && r.args.size() == 1 && known(r.args[0])) {
      out += "\n    (ontable " + r.args[0].symbol_name() + ")";
    }
  }
  for (const std::string& c : state.blocks.clear) {
    if (known(engine::Constant::symbol(c))) out += "\n    (clear " + c + ")";
  }
  for (const std::string& h : state.blocks.holding) out += "\n    (holding " + pddl_name(h) + ")";
  if (state.blocks.handempty) out += "\n    (handempty)";
  out += ")";
  out += "\n  (:goal " + (problem.goal.empty() ? std::string("(and)") : problem.goal) + ")";
  return out + ")\n";
}

std::string to_asp(const SceneState& state) {
  std::string out;
  const auto fact = [&](const std::string& p, std::initializer_list<std::string> args) {
    out += p;
    if (args.size() > 0) {
      out += "(";
      bool first = true;
      for (const std::string& a : args) {
        out += (first ? "" : ",") + asp_term(a);
        first = false;
      }
      out += ")";
    }
    out += ".\n";
  };
  for (const ObjectState& o : state.objects) {
    fact("object", {o.id});
    if (!o.type.empty()) fact("type", {o.id, o.type});
    if (!o.color.empty()) fact("color", {o.id, o.color});
    if (!o.size.empty()) fact("size", {o.id, o.size});
    if (o.in_scene) fact("in_scene", {o.id});
  }
  for (const Relation& r : state.relations) {
    if (r.name == "on" && r.args.size() == 2 && r.args[0].is_symbol() && r.args[1].is_symbol()) {
      fact("on", {r.args[0].symbol_name(), r.args[1].symbol_name()});
    } else if (r.name == "onTable" && r.args.size() == 1 && r.args[0].is_symbol()) {
      fact("on_table", {r.args[0].symbol_name()});
    }
  }
  for (const std::string& c : state.blocks.clear) fact("clear", {c});
  for (const std::string& h : state.blocks.holding) fact("holding", {h});
  if (state.blocks.handempty) fact("handempty", {});
  for (const std::string& u : state.blocks.unsupported) fact("unsupported", {u});
  return out;
}

}  // namespace scenekb::kb
