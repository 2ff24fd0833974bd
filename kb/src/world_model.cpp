// WorldModel: observations in, events fired; the KB read back for callers. The rule file is
// the policy; everything here is translation.
#include "scenekb/kb/world_model.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <variant>

#include "scenekb/engine/dependency_graph.h"
#include "scenekb/kb/builtins.h"

namespace scenekb::kb {

namespace {

// Kinect-like intrinsics (fx = fy = 525, 640 x 480): the full angles of its image.
const double kKinectHorizontalDeg = 2 * std::atan(320.0 / 525.0) * 180 / M_PI;
const double kKinectVerticalDeg = 2 * std::atan(240.0 / 525.0) * 180 / M_PI;

struct Event {
  const char* name;
  int arity;
};
constexpr Event kRecognition{"recognition", 15};
constexpr Event kSegment{"segment", 14};
constexpr Event kCameraMoved{"camera_moved", 9};
constexpr Event kTick{"tick", 0};

}  // namespace

struct WorldModel::State {
  explicit State(engine::EngineOptions options) : engine(std::move(options)) {
    add_geometry(engine.builtins());  // before any rule is compiled
  }
  engine::Engine engine;
  std::optional<rules::LiveRules> live;
  std::string path;
  std::vector<Listener> listeners;

  std::optional<engine::PredicateId> find(const char* name) const {
    return engine.find_predicate(name);
  }
  std::string text(engine::Term t) const { return engine::format_term(t, engine.symbols()); }
  engine::PredicateId event(const Event& e) const {
    auto p = find(e.name);
    if (!p || engine.arity(*p) != e.arity) {
      throw RuleFileError(path + ": the world model needs the event '" + e.name + "' with " +
                          std::to_string(e.arity) +
                          " arguments under 'events:' (see docs/world-model.md)");
    }
    return *p;
  }
  // The IN facts of `name`, or none if the rule file has no such predicate.
  std::vector<engine::FactId> facts(const char* name) const {
    auto p = find(name);
    return p ? engine.facts(*p) : std::vector<engine::FactId>{};
  }
};

WorldModel::WorldModel(const std::string& rules_path, engine::EngineOptions options)
    : state_(std::make_unique<State>(std::move(options))) {
  State& s = *state_;
  s.path = rules_path;
  s.live.emplace(s.engine);
  rules::LiveRules::Result loaded = s.live->load({rules_path});
  if (!loaded.applied) throw RuleFileError(rules::format(loaded.diagnostics, loaded.sources));
  for (const Event& e : {kRecognition, kSegment, kCameraMoved, kTick}) s.event(e);
}

WorldModel::~WorldModel() = default;

engine::ChangeSet WorldModel::observe(const Observation& observation) {
  State& s = *state_;
  engine::Engine& e = s.engine;
  std::vector<engine::Term> args;
  const auto numbers = [&](std::initializer_list<double> values) {
    for (double v : values) args.push_back(engine::Term::real(v));
  };
  const auto vector = [&](const Eigen::Vector3d& v) { numbers({v.x(), v.y(), v.z()}); };
  const auto rotation = [&](const Eigen::Quaterniond& q) { numbers({q.w(), q.x(), q.y(), q.z()}); };
  engine::Atom event;
  std::string source;
  if (const auto* r = std::get_if<Recognition>(&observation.what)) {
    event.predicate = s.event(kRecognition);
    for (const std::string* word : {&r->source, &r->type, &r->color, &r->size}) {
      args.push_back(e.symbol(*word));
    }
    vector(r->position);
    rotation(r->orientation);
    vector(r->extents);
    numbers({r->similarity});
    source = r->source;
  } else if (const auto* g = std::get_if<Segment>(&observation.what)) {
    event.predicate = s.event(kSegment);
    vector(g->centroid);
    rotation(g->orientation);
    vector(g->extents);
    args.push_back(engine::Term::integer(g->points));
    vector(g->hsv);
    source = "segmentation";
  } else if (const auto* c = std::get_if<CameraPose>(&observation.what)) {
    event.predicate = s.event(kCameraMoved);
    vector(c->position);
    rotation(c->orientation);
    numbers({c->horizontal_fov_deg.value_or(kKinectHorizontalDeg),
             c->vertical_fov_deg.value_or(kKinectVerticalDeg)});
    source = "camera";
  } else {
    event.predicate = s.event(kTick);
    source = "tick";
  }
  event.args = std::move(args);
  engine::ChangeSet changes = e.fire(event, {source, observation.t});
  if (!changes.empty()) {
    for (const Listener& l : s.listeners) l(changes);
  }
  return changes;
}

engine::ChangeSet WorldModel::observe(std::span<const Observation> frame) {
  engine::ChangeSet net;
  for (const Observation& o : frame) net = engine::ChangeSet::compose(net, observe(o));
  return net;
}

std::vector<ObjectState> WorldModel::objects() const {
  const State& s = *state_;
  const engine::Engine& e = s.engine;
  std::map<std::string, ObjectState> by_id;
  for (engine::FactId f : s.facts("object")) {
    const std::string id = s.text(e.atom(f).args[0]);
    by_id[id].id = id;
  }
  // An attribute fact: the object's state, if the object is known.
  const auto each = [&](const char* name, const auto& set) {
    for (engine::FactId f : s.facts(name)) {
      const engine::AtomView a = e.atom(f);
      if (a.args.empty()) continue;
      auto it = by_id.find(s.text(a.args[0]));
      if (it != by_id.end()) set(it->second, a.args);
    }
  };
  using Args = std::span<const engine::Term>;
  const auto word = [&](Args a) { return a.size() > 1 ? s.text(a[1]) : std::string(); };
  const auto number = [](engine::Term t) { return t.is_number() ? t.to_double() : 0.0; };
  each("type", [&](ObjectState& o, Args a) { o.type = word(a); });
  each("color", [&](ObjectState& o, Args a) { o.color = word(a); });
  each("size", [&](ObjectState& o, Args a) { o.size = word(a); });
  each("confidence", [&](ObjectState& o, Args a) {
    if (a.size() > 1) o.confidence = number(a[1]);
  });
  each("pose", [&](ObjectState& o, Args a) {
    if (a.size() >= 4) o.position = {number(a[1]), number(a[2]), number(a[3])};
  });
  each("in_scene", [](ObjectState& o, Args) { o.in_scene = true; });
  each("inView", [](ObjectState& o, Args) { o.in_view = true; });
  std::vector<ObjectState> out;
  out.reserve(by_id.size());
  for (auto& [id, o] : by_id) out.push_back(std::move(o));
  return out;
}

std::vector<std::vector<std::string>> WorldModel::relations() const {
  const State& s = *state_;
  std::vector<std::vector<std::string>> out;
  for (const char* name : {"on", "onTable", "near"}) {
    for (engine::FactId f : s.facts(name)) {
      std::vector<std::string> r{name};
      for (engine::Term t : s.engine.atom(f).args) r.push_back(s.text(t));
      out.push_back(std::move(r));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void WorldModel::subscribe(Listener listener) { state_->listeners.push_back(std::move(listener)); }

std::string WorldModel::explain(std::string_view atom) const {
  // Looked up, not parsed into the engine: asking about obj7 must not take the name obj7
  // from the next fresh identifier.
  const engine::Engine& e = state_->engine;
  const std::optional<engine::Atom> a = e.find_atom(atom);
  const std::optional<engine::FactId> f = a ? e.find(*a) : std::nullopt;
  if (!f || !e.is_in(*f)) return std::string(atom) + " does not hold\n";
  return e.explain(*f).to_string();
}

std::string WorldModel::why_not(std::string_view atom) const {
  const engine::Engine& e = state_->engine;
  const std::optional<engine::Atom> a = e.find_atom(atom);
  if (!a) return std::string(atom) + " does not hold: nothing in the KB or the rules names it\n";
  return e.why_not(*a).to_string();
}

std::vector<engine::UpdateRecord> WorldModel::history(std::string_view id) const {
  return state_->engine.history(id);
}

std::string WorldModel::to_json() const {
  nlohmann::ordered_json out;
  if (auto t = state_->engine.now()) out["t"] = *t;
  out["objects"] = nlohmann::ordered_json::array();
  for (const ObjectState& o : objects()) {
    nlohmann::ordered_json j;
    j["id"] = o.id;
    j["type"] = o.type;
    j["color"] = o.color;
    j["size"] = o.size;
    j["position"] = {o.position.x(), o.position.y(), o.position.z()};
    j["confidence"] = o.confidence;
    j["in_scene"] = o.in_scene;
    j["in_view"] = o.in_view;
    out["objects"].push_back(std::move(j));
  }
  out["relations"] = relations();
  return out.dump();
}

std::string WorldModel::to_dot() const { return engine::to_dot(state_->engine.dependency_graph()); }

rules::LiveRules::Result WorldModel::reload() {
  State& s = *state_;
  rules::LiveRules::Result r = s.live->load({s.path});
  if (r.applied && !r.changes.empty()) {
    for (const Listener& l : s.listeners) l(r.changes);
  }
  return r;
}

engine::Engine& WorldModel::engine() { return state_->engine; }
const engine::Engine& WorldModel::engine() const { return state_->engine; }

}  // namespace scenekb::kb
