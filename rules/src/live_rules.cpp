// Transactional reload of rule files into a live engine.
#include "scenekb/rules/live_rules.h"

#include <cstdio>
#include <set>

namespace scenekb::rules {

namespace {

std::string text_of(const engine::Constant& c) {
  if (c.is_symbol()) return "'" + c.symbol_name() + "'";
  if (c.is_int()) return std::to_string(c.int_value());
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", c.float_value());  // exact: 0.01 and 0.010000001 differ
  return buf;
}

std::string text_of(const engine::Pattern& p) {
  std::string s = p.predicate + "(";
  for (const engine::PatternArg& a : p.args) {
    switch (a.kind()) {
      case engine::PatternArg::Kind::kVariable:
        s += "?" + a.variable_name();
        break;
      case engine::PatternArg::Kind::kWildcard:
        s += "_";
        break;
      case engine::PatternArg::Kind::kConstant:
        s += text_of(a.constant_value());
        break;
    }
    s += ",";
  }
  return s + ")@" + p.location.to_string();
}

// Expr::to_string prints doubles rounded; constants are appended exactly.
void constants_of(const engine::Expr& e, std::string& out) {
  if (e.kind() == engine::Expr::Kind::kConstant) out += text_of(e.constant_value()) + ";";
  if (e.kind() == engine::Expr::Kind::kCall) {
    for (const engine::Expr& a : e.args()) constants_of(a, out);
  }
}

std::string text_of(const engine::Literal& l) {
  std::string s = std::to_string(static_cast<int>(l.kind)) + ":" + l.location.to_string() + ":";
  switch (l.kind) {
    case engine::Literal::Kind::kPositive:
    case engine::Literal::Kind::kNegated:
      return s + text_of(l.pattern);
    case engine::Literal::Kind::kTest:
    case engine::Literal::Kind::kAssign:
      s += l.variable + "=" + l.expr.to_string() + "[";
      constants_of(l.expr, s);
      return s + "]";
    case engine::Literal::Kind::kAggregate: {
      // Nested aggregates are not allowed, so this recursion is one level deep.
      const engine::Aggregate& a = *l.aggregate;
      s += l.variable + "=" + engine::aggregate_name(a.op) + "(" + a.witness + ",";
      if (a.value) {
        s += a.value->to_string() + "[";
        constants_of(*a.value, s);
        s += "]";
      }
      s += "|";
      for (const engine::Literal& inner : a.body) s += text_of(inner) + ";";
      return s + ")";
    }
  }
  return s;
}

}  // namespace

std::string fingerprint(const engine::Rule& rule) {
  std::string s = "rule " + rule.name + "@" + rule.location.to_string() + "\n";
  for (const engine::Literal& l : rule.body) s += text_of(l) + "\n";
  return s + "=> " + text_of(rule.head) + "\n";
}

namespace {

void append_branch(const std::vector<engine::Literal>& conditions,
                   const std::vector<engine::Action>& actions,
                   const std::vector<engine::FreshId>& fresh, std::string& s) {
  for (const engine::FreshId& f : fresh) s += "new " + f.variable + " " + f.prefix + "\n";
  for (const engine::Literal& l : conditions) s += text_of(l) + "\n";
  for (const engine::Action& a : actions) {
    s += std::to_string(static_cast<int>(a.kind)) + " " + a.predicate + "@" +
         a.location.to_string() + "(";
    for (const auto& arg : a.args) {
      if (arg) {
        s += arg->to_string() + "[";
        constants_of(*arg, s);
        s += "]";
      } else {
        s += "_";
      }
      s += ",";
    }
    s += ")\n";
  }
}

}  // namespace

std::string fingerprint(const engine::UpdateRule& rule) {
  const char* change = rule.on == engine::UpdateRule::On::kIn    ? "+"
                       : rule.on == engine::UpdateRule::On::kOut ? "-"
                                                                 : "";
  std::string s = "update " + rule.name + "@" + rule.location.to_string() + "\non " + change +
                  text_of(rule.trigger) + "\n";
  append_branch(rule.conditions, rule.actions, rule.fresh, s);
  for (const engine::UpdateAlternative& alt : rule.otherwise) {
    s += "else@" + alt.location.to_string() + "\n";
    append_branch(alt.conditions, alt.actions, alt.fresh, s);
  }
  return s;
}

namespace {

// What a reload does with one kind of rule, matched by name: remove the gone and changed
// ones, add the new and changed ones.
template <class R>
struct Plan {
  std::vector<const R*> add;
  std::vector<std::string> remove;
};

template <class R>
Plan<R> plan(const std::vector<R>& old, const std::vector<R>& next, LiveRules::Result& result) {
  std::map<std::string, const R*> before;
  for (const R& r : old) before[r.name] = &r;
  Plan<R> p;
  std::set<std::string> kept;
  for (const R& r : next) {
    kept.insert(r.name);
    auto it = before.find(r.name);
    if (it == before.end()) {
      p.add.push_back(&r);
      result.added.push_back(r.name);
    } else if (fingerprint(*it->second) != fingerprint(r)) {
      p.remove.push_back(r.name);
      p.add.push_back(&r);
      result.replaced.push_back(r.name);
    }
  }
  for (const auto& [name, rule] : before) {
    if (kept.count(name) == 0) {
      p.remove.push_back(name);
      result.removed.push_back(name);
    }
  }
  return p;
}

}  // namespace

LiveRules::LiveRules(engine::Engine& engine, LoadOptions options)
    : engine_(engine), options_(std::move(options)) {
  if (options_.builtins == nullptr) options_.builtins = &engine_.builtins();
}

LiveRules::Result LiveRules::load(const std::vector<std::string>& paths) {
  LoadResult loaded = load_rule_files(paths, options_);
  if (!loaded.rules) {
    Result r;
    r.diagnostics = std::move(loaded.diagnostics);
    r.sources = std::move(loaded.sources);
    return r;
  }
  Result r = apply(*loaded.rules);
  Diagnostics all = std::move(loaded.diagnostics);  // warnings of the load come first
  all.append(r.diagnostics);
  r.diagnostics = std::move(all);
  r.sources = std::move(loaded.sources);
  return r;
}

LiveRules::Result LiveRules::apply(const RuleSet& next) {
  Result result;
  // The vocabulary must fit what the engine holds: facts of a predicate keep their arity.
  for (const PredicateInfo& p : next.predicates()) {
    auto id = engine_.find_predicate(p.name);
    if (id && engine_.arity(*id) != p.arity) {
      result.diagnostics.error(p.location,
                               "'" + p.name + "' has " + std::to_string(engine_.arity(*id)) +
                                   " arguments in the running engine; a reload cannot change that",
                               p.name.size());
    }
  }
  if (result.diagnostics.has_errors()) return result;

  static const RuleSet kNothing;
  const RuleSet& before = current_ ? *current_ : kNothing;
  std::map<std::string, const engine::Rule*> old_rules;  // to put back if the engine refuses
  for (const engine::Rule& r : before.rules()) old_rules[r.name] = &r;
  const Plan<engine::Rule> rules = plan(before.rules(), next.rules(), result);
  const Plan<engine::UpdateRule> updates = plan(before.updates(), next.updates(), result);
  const std::vector<const engine::Rule*>& to_add = rules.add;
  const std::vector<std::string>& to_remove = rules.remove;
  const std::vector<const engine::UpdateRule*>& updates_to_add = updates.add;
  const std::vector<std::string>& updates_to_remove = updates.remove;

  // Removals first: every intermediate rule set is then a subset of `next`, which is
  // stratified, so no step can be refused for recursion through negation. The additions go in
  // as one batch: one stratification, all or nothing.
  next.declare(engine_);
  engine::ChangeSet changes;
  for (const std::string& name : to_remove) {
    changes = engine::ChangeSet::compose(changes, engine_.remove_rule(rule_ids_.at(name)));
    rule_ids_.erase(name);
  }
  std::vector<engine::UpdateRule> removed_update_copies;  // to put back on failure
  removed_update_copies.reserve(updates_to_remove.size());
  for (const std::string& name : updates_to_remove) {
    removed_update_copies.push_back(engine_.update_rule(update_ids_.at(name)));
  }
  for (const std::string& name : updates_to_remove) {
    engine_.remove_update_rule(update_ids_.at(name));
    update_ids_.erase(name);
  }
  std::vector<std::string> added_rules;
  std::vector<std::string> added_updates;
  engine::ChangeSet reacted;
  try {
    std::vector<engine::Rule> batch;
    batch.reserve(to_add.size());
    for (const engine::Rule* r : to_add) batch.push_back(*r);
    if (!batch.empty()) {
      engine::Engine::RulesAdded added = engine_.add_rules(batch);
      for (std::size_t i = 0; i < batch.size(); ++i) {
        rule_ids_[batch[i].name] = added.ids[i];
        added_rules.push_back(batch[i].name);
      }
      changes = engine::ChangeSet::compose(changes, added.changes);
    }
    for (const engine::UpdateRule* u : updates_to_add) {
      update_ids_[u->name] = engine_.add_update_rule(*u);
      added_updates.push_back(u->name);
    }
    // Updates triggered by facts going in or out react to the reload's net change, once, as
    // they would to the world's: not to each step's transient one (a rule replaced takes its
    // conclusions out and puts them back).
    reacted = engine_.react(changes);
  } catch (const engine::EngineError& e) {
    // Put the old rules back: the engine ends as it began.
    for (const std::string& name : added_updates) {
      engine_.remove_update_rule(update_ids_.at(name));
      update_ids_.erase(name);
    }
    for (const std::string& name : added_rules) {
      changes = engine::ChangeSet::compose(changes, engine_.remove_rule(rule_ids_.at(name)));
      rule_ids_.erase(name);
    }
    std::vector<engine::Rule> back;
    back.reserve(to_remove.size());
    for (const std::string& name : to_remove) back.push_back(*old_rules.at(name));
    if (!back.empty()) {
      engine::Engine::RulesAdded restored = engine_.add_rules(back);
      for (std::size_t i = 0; i < back.size(); ++i) rule_ids_[back[i].name] = restored.ids[i];
      changes = engine::ChangeSet::compose(changes, restored.changes);
    }
    for (const engine::UpdateRule& u : removed_update_copies) {
      update_ids_[u.name] = engine_.add_update_rule(u);
    }
    result.diagnostics.error(e.location(), e.detail());
    result.changes = std::move(changes);
    result.added.clear();
    result.removed.clear();
    result.replaced.clear();
    return result;
  }
  current_ = next;
  result.applied = true;
  result.changes =
      reacted.empty() ? std::move(changes) : engine::ChangeSet::compose(changes, reacted);
  return result;
}

}  // namespace scenekb::rules
