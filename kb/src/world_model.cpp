// WorldModel: observations in, events fired; the KB read back for callers. The rule file is
// the policy; everything here is translation.
#include "scenekb/kb/world_model.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <variant>

#include "scenekb/engine/dependency_graph.h"
#include "scenekb/kb/json_export.h"
#include "scenekb/kb/state.h"
#include "world_model_state.h"

namespace scenekb::kb {

namespace {

// Kinect-like intrinsics (fx = fy = 525, 640 x 480): the full angles of its image.
const double kKinectHorizontalDeg = 2 * std::atan(320.0 / 525.0) * 180 / M_PI;
const double kKinectVerticalDeg = 2 * std::atan(240.0 / 525.0) * 180 / M_PI;

}  // namespace

engine::PredicateId WorldModel::State::event(const Event& e) const {
  auto p = find(e.name);
  if (!p || engine.arity(*p) != e.arity) {
    throw RuleFileError(engine::SourceLocation{paths.back(), 0, 0},
                        std::string("the world model needs the event '") + e.name + "' with " +
                            std::to_string(e.arity) +
                            " arguments under 'events:' (see docs/world-model.md)");
  }
  return *p;
}

WorldModel::WorldModel(const std::string& rules_path, engine::EngineOptions options)
    : WorldModel(std::vector<std::string>{rules_path}, std::move(options)) {}

WorldModel::WorldModel(std::vector<std::string> rule_files, engine::EngineOptions options)
    : state_(std::make_unique<State>(std::move(options))) {
  State& s = *state_;
  if (rule_files.empty()) throw RuleFileError(engine::SourceLocation{}, "WorldModel: no rule file");
  s.paths = std::move(rule_files);
  s.live.emplace(s.engine);
  rules::LiveRules::Result loaded = s.live->load(s.paths);
  if (!loaded.applied) throw RuleFileError(loaded.diagnostics, loaded.sources);
  for (const Event& e : {kRecognition, kSegment, kCameraMoved, kTick}) s.event(e);
}

WorldModel::~WorldModel() = default;

FiredAs WorldModel::State::event_of(const Observation& observation) {
  if (std::string problem = observation_problem(observation); !problem.empty())
    throw std::invalid_argument("WorldModel::observe: " + problem);
  engine::Engine& e = engine;
  std::vector<engine::Term> args;
  const auto numbers = [&](std::initializer_list<double> values) {
    for (double v : values) args.push_back(engine::Term::real(v));
  };
  const auto vector = [&](const Eigen::Vector3d& v) { numbers({v.x(), v.y(), v.z()}); };
  const auto rotation = [&](const Eigen::Quaterniond& q) { numbers({q.w(), q.x(), q.y(), q.z()}); };
  FiredAs fired;
  if (const auto* r = std::get_if<Recognition>(&observation.what)) {
    fired.atom.predicate = event(kRecognition);
    for (const std::string* word : {&r->source, &r->type, &r->color, &r->size}) {
      args.push_back(e.symbol(*word));
    }
    vector(r->position);
    rotation(r->orientation);
    vector(r->extents);
    numbers({r->similarity});
    fired.source = r->source;
  } else if (const auto* g = std::get_if<Segment>(&observation.what)) {
    fired.atom.predicate = event(kSegment);
    vector(g->centroid);
    rotation(g->orientation);
    vector(g->extents);
    args.push_back(engine::Term::integer(g->points));
    vector(g->hsv);
    fired.source = g->source.empty() ? kSegment.name : g->source;
  } else if (const auto* c = std::get_if<CameraPose>(&observation.what)) {
    fired.atom.predicate = event(kCameraMoved);
    vector(c->position);
    rotation(c->orientation);
    numbers({c->horizontal_fov_deg.value_or(kKinectHorizontalDeg),
             c->vertical_fov_deg.value_or(kKinectVerticalDeg)});
    fired.source = "camera";
  } else {
    fired.atom.predicate = event(kTick);
    fired.source = "tick";
  }
  fired.atom.args = std::move(args);
  return fired;
}

engine::ChangeSet WorldModel::observe(const Observation& observation) {
  state_->refuse_if_notifying("observe");
  State& s = *state_;
  FiredAs fired = s.event_of(observation);
  engine::ChangeSet changes = s.engine.fire(fired.atom, {fired.source, observation.t});
  if (!changes.empty()) s.notify(changes);
  return changes;
}

engine::ChangeSet WorldModel::observe(std::span<const Observation> frame) {
  engine::ChangeSet net;
  for (const Observation& o : frame) net = engine::ChangeSet::compose(net, observe(o));
  return net;
}

namespace {

using Args = std::span<const engine::Term>;

double number(engine::Term t) { return t.is_number() ? t.to_double() : 0.0; }

// The order in which two facts of one attribute of one object are told apart (a file without
// `key:` may hold several): numbers by value, before symbols, by name. Both readers of
// ObjectState take the least, so they agree.
bool less_args(Args a, Args b, const engine::SymbolTable& symbols) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const engine::Term x = a[i], y = b[i];
    if (x.is_number() != y.is_number()) return x.is_number();
    if (x.is_number()) {
      if (x.to_double() != y.to_double()) return x.to_double() < y.to_double();
    } else if (!(x == y)) {
      return symbols.name(x.as_symbol()) < symbols.name(y.as_symbol());
    }
  }
  return a.size() < b.size();
}

// What ObjectState is read from: each predicate at the arity the model reads it at (a file
// that declares one otherwise has none of it), and how a fact's arguments (the id first)
// set the state.
struct Attribute {
  const char* predicate;
  int arity;
  void (*set)(ObjectState& o, Args a, const engine::SymbolTable& symbols);
};

// A symbol's own name (not the rule language's quoted form: ObjectState and the JSON hold
// values, not text to parse), or a number's text.
std::string name_of(engine::Term t, const engine::SymbolTable& symbols) {
  return t.is_symbol() ? symbols.name(t.as_symbol()) : engine::format_term(t, symbols);
}

const Attribute kAttributes[] = {
    {"type", 2, [](ObjectState& o, Args a, const auto& sy) { o.type = name_of(a[1], sy); }},
    {"color", 2, [](ObjectState& o, Args a, const auto& sy) { o.color = name_of(a[1], sy); }},
    {"size", 2, [](ObjectState& o, Args a, const auto& sy) { o.size = name_of(a[1], sy); }},
    {"confidence", 2, [](ObjectState& o, Args a, const auto&) { o.confidence = number(a[1]); }},
    {"last_seen", 2,
     [](ObjectState& o, Args a, const auto&) {
       if (a[1].is_number()) o.last_seen = a[1].to_double();
     }},
    {"pose", 8,
     [](ObjectState& o, Args a, const auto&) {
       o.position = {number(a[1]), number(a[2]), number(a[3])};
       o.orientation = Eigen::Quaterniond(number(a[4]), number(a[5]), number(a[6]), number(a[7]));
     }},
    {"pose", 4,
     [](ObjectState& o, Args a, const auto&) {
       o.position = {number(a[1]), number(a[2]), number(a[3])};
     }},
    {"extents", 4,
     [](ObjectState& o, Args a, const auto&) {
       o.extents = {number(a[1]), number(a[2]), number(a[3])};
     }},
    {"in_scene", 1, [](ObjectState& o, Args, const auto&) { o.in_scene = true; }},
    {"inView", 1, [](ObjectState& o, Args, const auto&) { o.in_view = true; }},
};

}  // namespace

std::vector<ObjectState> WorldModel::objects() const {
  const State& s = *state_;
  const engine::Engine& e = s.engine;
  const engine::SymbolTable& symbols = e.symbols();
  // The facts of `predicate` at `arity`, or none if the file declares it otherwise.
  const auto facts_at = [&](const char* predicate, int arity) {
    const std::optional<engine::PredicateId> p = e.find_predicate(predicate);
    return p && e.arity(*p) == arity ? e.facts(*p) : std::vector<engine::FactId>{};
  };
  std::map<std::string, ObjectState> by_id;
  for (engine::FactId f : facts_at("object", 1)) {
    const std::string id = name_of(e.atom(f).args[0], symbols);
    by_id[id].id = id;
  }
  for (std::size_t k = 0; k < std::size(kAttributes); ++k) {
    const Attribute& attribute = kAttributes[k];
    std::map<std::string, std::vector<engine::Term>> kept;  // the least fact so far, by id
    for (engine::FactId f : facts_at(attribute.predicate, attribute.arity)) {
      const engine::AtomView a = e.atom(f);
      const std::string id = name_of(a.args[0], symbols);
      auto it = by_id.find(id);
      if (it == by_id.end()) continue;
      auto [least, fresh] = kept.try_emplace(id, a.args.begin(), a.args.end());
      if (!fresh) {
        if (!less_args(a.args, least->second, symbols)) continue;
        least->second.assign(a.args.begin(), a.args.end());
      }
      attribute.set(it->second, a.args, symbols);
    }
  }
  std::vector<ObjectState> out;
  out.reserve(by_id.size());
  for (auto& [id, o] : by_id) out.push_back(std::move(o));
  return out;
}

std::optional<ObjectState> WorldModel::object(std::string_view id) const {
  const State& s = *state_;
  const engine::Engine& e = s.engine;
  const engine::SymbolTable& symbols = e.symbols();
  // The least fact `predicate(id, ...)` at `arity` that holds, if any: a query bound to the
  // id (an index lookup), not a scan of the KB.
  const auto least = [&](const char* predicate,
                         int arity) -> std::optional<std::vector<engine::Term>> {
    const std::optional<engine::PredicateId> p = e.find_predicate(predicate);
    if (!p || e.arity(*p) != arity) return std::nullopt;
    engine::Pattern pattern{
        predicate, {engine::PatternArg(engine::Constant::symbol(std::string(id)))}, {}};
    for (int i = 1; i < arity; ++i) pattern.args.push_back(engine::var("v" + std::to_string(i)));
    std::optional<std::vector<engine::Term>> best;
    for (const engine::Solution& found : e.query({engine::Literal::positive(pattern)})) {
      std::vector<engine::Term> args{engine::Term::symbol(symbols.find(id))};
      for (int i = 1; i < arity; ++i) args.push_back(found.at("v" + std::to_string(i)));
      if (!best || less_args(args, *best, symbols)) best = std::move(args);
    }
    return best;
  };
  if (!least("object", 1)) return std::nullopt;
  ObjectState o;
  o.id = std::string(id);
  for (const Attribute& attribute : kAttributes)
    if (auto args = least(attribute.predicate, attribute.arity)) attribute.set(o, *args, symbols);
  return o;
}

std::string Relation::to_string() const {
  std::string s = name + "(";
  for (std::size_t i = 0; i < args.size(); ++i) s += (i > 0 ? ", " : "") + args[i].to_text();
  return s + ")";
}

std::vector<std::string> WorldModel::exported() const {
  const rules::RuleSet* rules = state_->live->current();
  return rules != nullptr ? rules->exports() : std::vector<std::string>{};
}

const rules::RuleSet* WorldModel::rule_set() const { return state_->live->current(); }

std::vector<std::string> WorldModel::rule_files() const {
  const rules::RuleSet* rules = state_->live->current();
  return rules != nullptr ? rules->files() : state_->paths;
}

std::vector<Relation> WorldModel::relations() const {
  const State& s = *state_;
  std::vector<Relation> out;
  for (const std::string& name : exported()) {
    for (engine::FactId f : s.facts(name.c_str())) {
      Relation r{name, {}};
      for (engine::Term t : s.engine.atom(f).args) r.args.push_back(s.constant(t));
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

std::string WorldModel::to_json() const { return to_json_text(state()); }

std::string WorldModel::to_dot() const { return engine::to_dot(state_->engine.dependency_graph()); }

rules::LiveRules::Result WorldModel::reload() {
  State& s = *state_;
  s.refuse_if_notifying("reload");
  rules::LiveRules::Result r = s.live->load(s.paths);
  if (r.applied && !r.changes.empty()) s.notify(r.changes);
  return r;
}

engine::Engine& WorldModel::engine() { return state_->engine; }
const engine::Engine& WorldModel::engine() const { return state_->engine; }

}  // namespace scenekb::kb
