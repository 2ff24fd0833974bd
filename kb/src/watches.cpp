// Watched queries: each is a derived rule of its own, `watch_N(?vars) :- conditions`, so the
// engine keeps its answers as it keeps any conclusion, at the cost of the facts it reads,
// and a change of its answers is a change of watch_N's facts in the change set that every
// listener gets. Nothing is re-evaluated per change: notify() only looks up each changed
// fact's predicate.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "world_model_state.h"

namespace scenekb::kb {

namespace {

// The variables a body binds (its positive patterns and lets, outside aggregates), in the
// order they first appear: the watch's answers.
std::vector<std::string> bound_variables(const std::vector<engine::Literal>& body) {
  std::vector<std::string> out;
  const auto add = [&](const std::string& v) {
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  };
  for (const engine::Literal& l : body) {
    if (l.kind == engine::Literal::Kind::kPositive) {
      for (const engine::PatternArg& a : l.pattern.args) {
        if (a.kind() == engine::PatternArg::Kind::kVariable) add(a.variable_name());
      }
    } else if (l.kind == engine::Literal::Kind::kAssign ||
               l.kind == engine::Literal::Kind::kAggregate) {
      add(l.variable);
    }
  }
  return out;
}

// The model's rule files, read again (they loaded, so they are rule files; one that grew
// past the loader's limit since is refused as the loader would).
std::optional<std::string> read_from_disk(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > rules::LoadOptions{}.max_file_bytes) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

void WorldModel::State::notify(const engine::ChangeSet& changes) {
  notifying = true;
  struct Done {
    bool& flag;
    ~Done() { flag = false; }
  } done{notifying};
  for (std::size_t i = 0, n = listeners.size(); i < n; ++i) listeners[i](changes);
  if (watches.empty()) return;
  std::map<std::uint64_t, WatchUpdate> updates;
  for (const engine::Change c : changes) {
    const auto it = watch_of_predicate.find(c.atom.predicate.value());
    if (it == watch_of_predicate.end()) continue;
    const WatchedQuery& w = watches.at(it->second);
    Answer answer;
    for (std::size_t i = 0; i < w.variables.size() && i < c.atom.args.size(); ++i) {
      answer.emplace(w.variables[i], constant(c.atom.args[i]));
    }
    WatchUpdate& u = updates[it->second];
    (c.in ? u.gained : u.lost).push_back(std::move(answer));
  }
  for (auto& [id, u] : updates) {
    const WatchedQuery& w = watches.at(id);
    u.watch = id;
    u.answers = engine.facts(w.head).size();
    u.cause = &changes;
    std::sort(u.gained.begin(), u.gained.end());
    std::sort(u.lost.begin(), u.lost.end());
    w.callback(u);
  }
}

std::uint64_t WorldModel::watch(const std::vector<engine::Literal>& conditions,
                                WatchCallback callback) {
  State& s = *state_;
  s.refuse_if_notifying("watch");
  if (!callback) throw std::invalid_argument("WorldModel::watch: no callback");
  std::uint64_t id = s.next_watch;
  std::string name = "watch_" + std::to_string(id);
  while (s.engine.find_predicate(name)) name = "watch_" + std::to_string(++id);
  engine::Rule rule;
  rule.name = name;
  rule.body = conditions;
  rule.head.predicate = name;
  const std::vector<std::string> variables = bound_variables(conditions);
  for (const std::string& v : variables) rule.head.args.push_back(engine::var(v));
  const engine::Engine::RuleAdded added = s.engine.add_rule(rule);  // may throw: nothing changed
  WatchedQuery w;
  w.rule = added.id;
  w.head = *s.engine.find_predicate(name);
  w.variables = variables;
  w.callback = std::move(callback);
  s.watch_of_predicate[w.head.value()] = id;
  s.watches.emplace(id, std::move(w));
  s.next_watch = id + 1;
  return id;
}

std::uint64_t WorldModel::watch(std::string_view conditions, WatchCallback callback) {
  State& s = *state_;
  s.refuse_if_notifying("watch");
  // Compiled as a rule of one more file after the model's own, so that the conditions may use
  // everything those files declare (predicates, fields, parameters, groups).
  static const std::string kName = "<watch>";
  const std::string text =
      "version: 1\nrules:\n  watch: watch if " + std::string(conditions) + "\n";
  rules::LoadOptions options;
  options.builtins = &s.engine.builtins();
  options.read_file = [&](const std::string& path) -> std::optional<std::string> {
    return path == kName ? std::optional<std::string>(text) : read_from_disk(path);
  };
  std::vector<std::string> files = s.paths;
  files.push_back(kName);
  rules::LoadResult loaded = rules::load_rule_files(files, options);
  if (!loaded.rules) throw RuleFileError(loaded.diagnostics, loaded.sources);
  for (const engine::Rule& r : loaded.rules->rules()) {
    if (r.name == "watch" && r.location.file == kName) return watch(r.body, std::move(callback));
  }
  throw RuleFileError(engine::SourceLocation{kName, 3, 3}, "the watched query compiled to no rule");
}

void WorldModel::unwatch(std::uint64_t watch) {
  State& s = *state_;
  s.refuse_if_notifying("unwatch");
  const auto it = s.watches.find(watch);
  if (it == s.watches.end())
    throw std::invalid_argument("WorldModel::unwatch: no watch " + std::to_string(watch));
  s.engine.remove_rule(it->second.rule);
  s.watch_of_predicate.erase(it->second.head.value());
  s.watches.erase(it);
}

std::vector<Answer> WorldModel::answers(std::uint64_t watch) const {
  const State& s = *state_;
  const auto it = s.watches.find(watch);
  if (it == s.watches.end())
    throw std::invalid_argument("WorldModel::answers: no watch " + std::to_string(watch));
  std::vector<Answer> out;
  for (engine::FactId f : s.engine.facts(it->second.head)) {
    Answer answer;
    const engine::AtomView atom = s.engine.atom(f);
    for (std::size_t i = 0; i < it->second.variables.size(); ++i) {
      answer.emplace(it->second.variables[i], s.constant(atom.args[i]));
    }
    out.push_back(std::move(answer));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace scenekb::kb
