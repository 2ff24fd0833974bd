// Compiling rules: variables to slots, negations with local variables to auxiliary rules, and a
// join plan per positive pattern (the semi-naive "delta" plans) plus a full plan.
#include <algorithm>
#include <set>

#include "aggregates.h"
#include "atomically.h"
#include "scenekb/engine/syntax.h"

#include "engine_impl.h"
#include "literal_variables.h"
#include "planner.h"
#include "predicate_checkpoint.h"
#include "store_inline.h"

namespace scenekb::engine::internal {

int SlotMap::find(const std::string& name) const {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::uint32_t SlotMap::add(const std::string& name) {
  int existing = find(name);
  if (existing >= 0) return static_cast<std::uint32_t>(existing);
  names.push_back(name);
  return static_cast<std::uint32_t>(names.size() - 1);
}

namespace {

/// `source` is the rule as derived (negations rewritten); `written` the rule as the author wrote
/// it, which why_not searches and explain shows (the two differ only in negated literals).
CompiledRule compile_rule(EngineImpl& engine, const Rule& source, const Rule& written, RuleId id) {
  CompiledRule rule;
  rule.id = id;
  rule.source = written;
  const SourceLocation& loc = source.location;
  std::vector<int> positive_number;
  std::vector<int> negated_number;
  number_literals(source.body, positive_number, negated_number);
  for (std::size_t i = 0; i < source.body.size(); ++i) {
    if (source.body[i].kind == Literal::Kind::kPositive) {
      rule.positive_literal.push_back(static_cast<std::uint32_t>(i));
    } else if (source.body[i].kind == Literal::Kind::kNegated) {
      rule.negated_literal.push_back(static_cast<std::uint32_t>(i));
    }
  }
  // Slots: every variable of the body and head, in order of appearance.
  for (const Literal& l : source.body) {
    for (const std::string& v : literal_variables(l)) rule.slots.add(v);
  }
  std::set<std::string> binders = binding_variables(source.body);
  const SourceLocation& head_loc = source.head.location.known() ? source.head.location : loc;
  for (const PatternArg& a : source.head.args) {
    if (a.kind() == PatternArg::Kind::kWildcard) {
      throw RuleError("the head of rule '" + source.name + "' has a wildcard", head_loc);
    }
    if (a.kind() == PatternArg::Kind::kVariable && binders.count(a.variable_name()) == 0) {
      throw RuleError("variable " + var_text(a.variable_name()) + " in the head of rule '" +
                          source.name + "' is not bound by its body",
                      head_loc);
    }
  }
  Planner derive(engine, source.body, rule.slots, rule.constants, true, loc, positive_number,
                 negated_number);
  rule.full_plan = derive.plan(-1, {});
  rule.stats.plans = 1;
  for (std::size_t i = 0; i < source.body.size(); ++i) {
    if (positive_number[i] < 0) continue;
    rule.delta_plans.push_back(derive.plan(static_cast<int>(i), {}));
    // Already declared by the full plan above, so this cannot throw.
    const Pattern& p = source.body[i].pattern;
    rule.positive.push_back(engine.predicate(p.predicate, static_cast<int>(p.args.size())));
  }
  // Head.
  try {
    rule.head = engine.predicate(source.head.predicate, static_cast<int>(source.head.args.size()));
  } catch (const ArityError& e) {
    throw ArityError(e.detail(), head_loc);
  }
  std::vector<std::string> head_vars;
  for (const PatternArg& a : source.head.args) {
    if (a.kind() == PatternArg::Kind::kConstant) {
      Term t = to_term(a.constant_value(), engine.symbols_);
      auto it = std::find(rule.constants.begin(), rule.constants.end(), t);
      std::uint32_t c = static_cast<std::uint32_t>(it - rule.constants.begin());
      if (it == rule.constants.end()) rule.constants.push_back(t);
      rule.head_args.push_back({ArgOp::Kind::kCheckConst, c});
      rule.why_not_head.push_back({ArgOp::Kind::kCheckConst, c});
    } else {
      std::uint32_t s = rule.slots.add(a.variable_name());
      rule.head_args.push_back({ArgOp::Kind::kCheckSlot, s});
      bool repeated =
          std::find(head_vars.begin(), head_vars.end(), a.variable_name()) != head_vars.end();
      rule.why_not_head.push_back({repeated ? ArgOp::Kind::kCheckSlot : ArgOp::Kind::kBind, s});
      if (!repeated) head_vars.push_back(a.variable_name());
    }
  }
  rule.derived_slots = rule.slots.names.size();
  rule.derive_body = source.body;
  rule.positive_number = positive_number;
  rule.negated_number = negated_number;
  rule.location = loc;
  // Variables local to a written negation get slots after the derivation's, for why_not only.
  for (const Literal& l : written.body) {
    for (const std::string& v : literal_variables(l)) rule.slots.add(v);
  }
  Planner query(engine, written.body, rule.slots, rule.constants, false, loc, positive_number,
                negated_number);
  query.create_indexes = false;
  rule.why_not_plan = query.plan(-1, head_vars);
  // Tests, compiled again with everything bound, for explain.
  auto all_bound = [&](const std::string& v) { return rule.slots.find(v); };
  for (std::size_t i = 0; i < source.body.size(); ++i) {
    const Literal& l = source.body[i];
    if (l.kind != Literal::Kind::kTest) continue;
    TestTrace trace;
    trace.literal = static_cast<std::uint32_t>(i);
    trace.whole = compile(l.expr, all_bound, engine.symbols_, engine.builtins_, loc);
    if (l.expr.kind() == Expr::Kind::kCall) {
      for (const Expr& operand : l.expr.args()) {
        trace.operands.push_back(
            compile(operand, all_bound, engine.symbols_, engine.builtins_, loc));
      }
    }
    rule.tests.push_back(std::move(trace));
  }
  return rule;
}

/// The auxiliary rule whose justifications support an aggregate's results. It is never
/// matched; its one "negated" step on the contributors places the results in a stratum above
/// them, so that every contributor is final when the results are computed.
CompiledRule aggregate_rule(EngineImpl& engine, const SplitAggregate& split, AggregateState& state,
                            RuleId id, int index) {
  CompiledRule rule;
  rule.id = id;
  rule.auxiliary = true;
  rule.aggregate = index;
  rule.source.name = split.name;
  rule.source.location = split.result.location;
  rule.source.head = split.result;
  try {
    rule.head =
        engine.predicate(split.result.predicate, static_cast<int>(split.result.args.size()));
  } catch (const ArityError& e) {
    throw ArityError(e.detail(), split.result.location);
  }
  state.result = rule.head;
  Step step;
  step.kind = Step::Kind::kNegation;
  step.predicate = state.contributors;
  rule.full_plan.steps.push_back(step);
  if (state.group_arity > 0) {
    const std::uint64_t mask = ~std::uint64_t{0} >> (64 - state.group_arity);
    state.group_index = engine.ensure_index(state.contributors, mask);
    state.result_index = engine.ensure_index(state.result, mask);
  }
  return rule;
}

/// Rewrites negated conditions that have variables bound nowhere else (`not on(?other, ?x)`,
/// `not on(_, ?x)`) into a negation of an auxiliary predicate derived by its own rule:
/// `some(?x) :- on(?other, ?x)` and `not some(?x)`. The justification then names one ground
/// atom to be OUT, which the truth maintenance can track.
std::vector<Rule> split_negations(Rule& rule) {
  std::vector<Rule> aux;
  std::set<std::string> binders = binding_variables(rule.body);
  for (std::size_t i = 0; i < rule.body.size(); ++i) {
    Literal& l = rule.body[i];
    if (l.kind != Literal::Kind::kNegated) continue;
    bool local = false;
    std::vector<PatternArg> outer;
    std::vector<std::string> seen;
    for (const PatternArg& a : l.pattern.args) {
      if (a.kind() == PatternArg::Kind::kWildcard) {
        local = true;
      } else if (a.kind() == PatternArg::Kind::kVariable) {
        if (binders.count(a.variable_name()) == 0) {
          local = true;
        } else if (std::find(seen.begin(), seen.end(), a.variable_name()) == seen.end()) {
          seen.push_back(a.variable_name());
          outer.push_back(a);
        }
      }
    }
    if (!local) continue;
    Rule r;
    r.name = rule.name + "/not#" + std::to_string(i);
    r.location = l.location.known() ? l.location : rule.location;
    r.body.push_back(Literal::positive(l.pattern));
    // The arity is part of the name: predicates are never undeclared, and a later rule of the
    // same name (a reloaded one) may negate a pattern of another shape at the same place.
    r.head = {"__some:" + rule.name + "#" + std::to_string(i) + "/" + std::to_string(outer.size()),
              outer, r.location};
    l.pattern = r.head;
    aux.push_back(std::move(r));
  }
  return aux;
}

// Bounds that keep every recursion over a rule shallow and every count in its field: a
// justification stores its list lengths in 16 bits, and compiling, printing and explaining
// recurse over expressions at most kMaxExpressionDepth deep.
constexpr std::size_t kMaxBodyLiterals = 4096;

// The depth of `e`'s tree, without recursion (the tree may come from anywhere).
std::size_t expression_depth(const Expr& root) {
  std::size_t deepest = 0;
  std::vector<std::pair<const Expr*, std::size_t>> stack{{&root, 1}};
  while (!stack.empty()) {
    auto [e, depth] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, depth);
    if (depth > Engine::kMaxExpressionDepth) return depth;  // deep enough to refuse
    if (e->kind() != Expr::Kind::kCall) continue;
    for (const Expr& a : e->args()) stack.emplace_back(&a, depth + 1);
  }
  return deepest;
}

void check_name(const std::string& name, const SourceLocation& where) {
  if (std::string problem = predicate_name_problem(name); !problem.empty()) {
    throw RuleError(problem, where);
  }
}

// A pattern's name, an expression's depth.
void check_literal(const Literal& l, const SourceLocation& at) {
  if (l.kind == Literal::Kind::kPositive || l.kind == Literal::Kind::kNegated) {
    check_name(l.pattern.predicate, at);
  } else if (expression_depth(l.expr) > Engine::kMaxExpressionDepth) {
    throw RuleError("expression nested too deeply (more than " +
                        std::to_string(Engine::kMaxExpressionDepth) + " levels)",
                    at);
  }
}

// What a rule from outside may not contain, checked before anything is compiled.
void check_source(const Rule& source) {
  if (source.name.empty()) throw RuleError("a rule needs a name", source.location);
  if (source.body.empty()) {
    throw RuleError("rule '" + source.name + "' has no conditions", source.location);
  }
  if (source.body.size() > kMaxBodyLiterals) {
    throw RuleError("rule '" + source.name + "' has " + std::to_string(source.body.size()) +
                        " conditions; at most " + std::to_string(kMaxBodyLiterals) +
                        " are supported",
                    source.location);
  }
  check_name(source.head.predicate,
             source.head.location.known() ? source.head.location : source.location);
  for (const Literal& l : source.body) {
    const SourceLocation& at = where(l, source.location);
    if (l.kind != Literal::Kind::kAggregate) {
      check_literal(l, at);
      continue;
    }
    if (!l.aggregate) throw RuleError("an aggregate condition without its aggregate", at);
    if (l.aggregate->body.size() > kMaxBodyLiterals) {
      throw RuleError("an aggregate of rule '" + source.name + "' has more than " +
                          std::to_string(kMaxBodyLiterals) + " conditions",
                      at);
    }
    if (l.aggregate->value) EngineImpl::check_expression_depth(*l.aggregate->value, at);
    for (const Literal& inner : l.aggregate->body) {
      const SourceLocation& inner_at = where(inner, at);
      if (inner.kind == Literal::Kind::kAggregate) {
        throw RuleError("an aggregate cannot contain another aggregate", inner_at);
      }
      check_literal(inner, inner_at);
    }
  }
}

// Adds `delta` to the reference counts of what `rule` derives and negates.
void count_references(EngineImpl& e, const CompiledRule& rule, int delta) {
  e.pred(rule.head).deriving_rules += static_cast<std::uint32_t>(delta);
  for (const Step& s : rule.full_plan.steps) {
    if (s.kind == Step::Kind::kNegation)
      e.pred(s.predicate).negated_by += static_cast<std::uint32_t>(delta);
  }
}

}  // namespace

void EngineImpl::check_expression_depth(const Expr& e, const SourceLocation& where) {
  if (expression_depth(e) > Engine::kMaxExpressionDepth) {
    throw RuleError("expression nested too deeply (more than " +
                        std::to_string(Engine::kMaxExpressionDepth) + " levels)",
                    where);
  }
}

void EngineImpl::check_derivable(const CompiledRule& rule) const {
  const PredicateData& head = pred(rule.head);
  const CompiledRule& shown = rule.auxiliary ? rules_[rule.parent.value()] : rule;
  const SourceLocation& at =
      shown.source.head.location.known() ? shown.source.head.location : shown.source.location;
  if (head.premises > 0) {
    throw RuleError("rule '" + shown.source.name + "' derives '" + head.name +
                        "', which has premises: a predicate is either asserted or derived",
                    at);
  }
  for (const CompiledUpdate& u : updates_) {
    if (!u.alive) continue;
    for (const CompiledUpdate::Branch& b : u.branches) {
      for (const CompiledAction& a : b.actions) {
        if (a.kind == Action::Kind::kAssert && a.predicate == rule.head) {
          throw RuleError("rule '" + shown.source.name + "' derives '" + head.name +
                              "', which update '" + u.source.name +
                              "' asserts: a predicate is either asserted or derived",
                          at);
        }
      }
    }
  }
}

std::vector<RuleId> EngineImpl::add_rules(std::span<const Rule> sources, ChangeSet& changes) {
  std::set<std::string> names;
  for (const Rule& source : sources) {
    check_source(source);
    if (rule_names_.count(source.name) > 0 || !names.insert(source.name).second) {
      throw RuleError("a rule named '" + source.name + "' already exists", source.location);
    }
  }
  PredicateCheckpoint checkpoint(*this);
  const std::size_t first = rules_.size();
  std::vector<CompiledRule> compiled;
  std::vector<RuleId> ids;
  std::vector<AggregateState> aggregates;
  for (const Rule& source : sources) {
    Rule main = source;
    std::vector<SplitAggregate> split = split_aggregates(main);
    const Rule written = main;  // negations as written, aggregates as patterns on results
    std::vector<Rule> aux;
    std::vector<std::size_t> solution_rule;  // in aux, for each aggregate
    for (SplitAggregate& a : split) {
      for (Rule& r : split_negations(a.contributors)) aux.push_back(std::move(r));
      solution_rule.push_back(aux.size());
      aux.push_back(a.contributors);
    }
    // The empty groups of counts and sums: rules of their own, shown under the rule's name,
    // with "no solution" as written (before their negations are split).
    std::vector<Rule> zeros = zero_rules(main, split);
    std::vector<std::pair<std::size_t, Rule>> zero_written;  // index in aux, as written
    for (Rule& z : zeros) {
      z.name = source.name;
      const Rule as_written = z;
      for (Rule& r : split_negations(z)) aux.push_back(std::move(r));
      zero_written.emplace_back(aux.size(), as_written);
      aux.push_back(std::move(z));
    }
    for (Rule& r : split_negations(main)) aux.push_back(std::move(r));
    const std::size_t base = first + compiled.size();
    for (std::size_t i = 0; i < aux.size(); ++i) {
      const Rule* shown = &aux[i];
      for (const auto& [at, w] : zero_written) {
        if (at == i) shown = &w;
      }
      compiled.push_back(
          compile_rule(*this, aux[i], *shown, RuleId(static_cast<RuleId::Underlying>(base + i))));
      compiled.back().auxiliary = true;
    }
    for (std::size_t k = 0; k < split.size(); ++k) {
      const RuleId rid(static_cast<RuleId::Underlying>(base + aux.size() + k));
      AggregateState state = std::move(split[k].state);
      state.rule = rid;
      state.contributors = compiled[base - first + solution_rule[k]].head;
      compiled.push_back(aggregate_rule(*this, split[k], state, rid,
                                        static_cast<int>(aggregates_.size() + aggregates.size())));
      aggregates.push_back(std::move(state));
    }
    const RuleId id(static_cast<RuleId::Underlying>(base + aux.size() + split.size()));
    compiled.push_back(compile_rule(*this, main, written, id));
    // Shown as written (Engine::rule, explain, why_not): the aggregates replaced in place, so
    // every literal keeps its index.
    compiled.back().source = source;
    for (std::size_t i = base - first; i + 1 < compiled.size(); ++i) compiled[i].parent = id;
    ids.push_back(id);
  }
  for (const CompiledRule& r : compiled) {
    if (!r.auxiliary) check_derivable(r);
  }
  // Strata first: a set that recurses through negation is refused before anything else
  // changes. Most additions leave every stratum as it is and need no stratification.
  bool restratified = false;
  const std::size_t first_aggregate = aggregates_.size();
  const auto forget_new_aggregates = [&] {
    aggregates_.erase(aggregates_.begin() + static_cast<long>(first_aggregate), aggregates_.end());
  };
  try {
    for (CompiledRule& r : compiled) rules_.push_back(std::move(r));
    for (AggregateState& a : aggregates) aggregates_.push_back(std::move(a));
    if (!strata_admit(first)) {
      stratify();
      restratified = true;
    }
  } catch (...) {
    rules_.erase(rules_.begin() + static_cast<long>(first), rules_.end());
    forget_new_aggregates();
    stratify();  // the previous rule set was stratified
    throw;
  }
  checkpoint.commit();
  auto undo = [&] {
    for (PredicateData& p : predicates_) {
      std::erase_if(p.triggers, [&](const Trigger& t) { return t.rule.value() >= first; });
    }
    for (std::size_t r = first; r < rules_.size(); ++r) {
      if (!rules_[r].auxiliary) rule_names_.erase(rules_[r].source.name);
    }
    rules_.erase(rules_.begin() + static_cast<long>(first), rules_.end());
    forget_new_aggregates();
    relink_aggregates();
    recount_rule_references();
    stratify();
    update_trigger_strata({});
  };
  return atomically(
      [&] {
        relink_aggregates();
        std::vector<PredicateId> triggered;
        for (std::size_t r = first; r < rules_.size(); ++r) {
          CompiledRule& rule = rules_[r];
          for (std::size_t pos = 0; pos < rule.positive.size(); ++pos) {
            pred(rule.positive[pos]).triggers.push_back({rule.id, static_cast<int>(pos)});
            triggered.push_back(rule.positive[pos]);
          }
          count_references(*this, rule, 1);
          if (!rule.auxiliary) rule_names_.emplace(rule.source.name, rule.id);
        }
        update_trigger_strata(restratified ? std::span<const PredicateId>() : triggered);
        begin_operation();
        for (std::size_t r = first; r < rules_.size(); ++r) {
          match_full(RuleId(static_cast<RuleId::Underlying>(r)));
        }
        propagate();
        changes = finish_operation();
        return ids;
      },
      undo);
}

void EngineImpl::recount_rule_references() {
  for (PredicateData& p : predicates_) {
    p.deriving_rules = 0;
    p.negated_by = 0;
  }
  for (const CompiledRule& r : rules_) {
    if (r.alive) count_references(*this, r, 1);
  }
}

ChangeSet EngineImpl::remove_rule(RuleId id) {
  if (!id.valid() || id.value() >= rules_.size() || !rules_[id.value()].alive ||
      rules_[id.value()].auxiliary) {
    throw InvalidIdError("no rule has id " + std::to_string(id.value()) + " in this engine");
  }
  std::vector<RuleId> doomed;
  for (const CompiledRule& r : rules_) {
    if (r.alive && (r.id == id || (r.auxiliary && r.parent == id))) doomed.push_back(r.id);
  }
  auto undo = [&] {
    for (RuleId r : doomed) {
      CompiledRule& rule = rules_[r.value()];
      rule.alive = true;
      for (PredicateId p : rule.positive) {
        std::erase_if(pred(p).triggers, [&](const Trigger& t) { return t.rule == r; });
      }
      for (std::size_t pos = 0; pos < rule.positive.size(); ++pos) {
        pred(rule.positive[pos]).triggers.push_back({r, static_cast<int>(pos)});
      }
      if (!rule.auxiliary) rule_names_.emplace(rule.source.name, r);
    }
    relink_aggregates();
    recount_rule_references();
    stratify();
    update_trigger_strata({});
  };
  return atomically(
      [&] {
        begin_operation();
        for (RuleId r : doomed) {
          CompiledRule& rule = rules_[r.value()];
          rule.alive = false;
          count_references(*this, rule, -1);
          if (!rule.auxiliary) rule_names_.erase(rule.source.name);
          for (PredicateId p : rule.positive) {
            std::erase_if(pred(p).triggers, [&](const Trigger& t) { return t.rule == r; });
          }
        }
        relink_aggregates();
        // Strata before candidates: a candidate is queued in its predicate's stratum. Queued
        // in the old one, a head that drops a stratum (its last rule gone) went OUT after the
        // gain phase of the facts that negate it, and those were never derived.
        stratify();
        update_trigger_strata({});
        for (std::size_t j = 0; j < justification_slots(); ++j) {
          Justification& just = justs_[j];
          if (!just.alive || std::find(doomed.begin(), doomed.end(), just.rule) == doomed.end()) {
            continue;
          }
          const FactId head = just.head;
          delete_justification(JustificationId(static_cast<JustificationId::Underlying>(j)));
          note_loss_candidate(head);
        }
        propagate();
        return finish_operation();
      },
      undo);
}

}  // namespace scenekb::engine::internal
