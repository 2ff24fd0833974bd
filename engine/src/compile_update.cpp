// Compiling queries and update rules: conjunctions matched against the facts that are IN now.
#include "engine_impl.h"
#include "literal_variables.h"
#include "planner.h"
#include "predicate_checkpoint.h"
#include "scenekb/engine/syntax.h"

namespace scenekb::engine::internal {

namespace {

// Names and expressions from outside: no reserved or malformed predicate name, no expression
// deeper than the compilers' recursion allows.
void check_conditions(const std::vector<Literal>& conditions, const SourceLocation& fallback) {
  for (const Literal& l : conditions) {
    const SourceLocation& at = where(l, fallback);
    if (l.kind == Literal::Kind::kAggregate) {
      throw RuleError("aggregates are allowed in rules only, not in queries or updates", at);
    }
    if (l.kind == Literal::Kind::kPositive || l.kind == Literal::Kind::kNegated) {
      if (std::string problem = predicate_name_problem(l.pattern.predicate); !problem.empty()) {
        throw RuleError(problem, at);
      }
    } else {
      EngineImpl::check_expression_depth(l.expr, at);
    }
  }
}

void check_actions(const std::vector<Action>& actions, const SourceLocation& fallback) {
  for (const Action& a : actions) {
    const SourceLocation& aloc = a.location.known() ? a.location : fallback;
    if (std::string problem = predicate_name_problem(a.predicate); !problem.empty()) {
      throw RuleError(problem, aloc);
    }
    for (const std::optional<Expr>& arg : a.args) {
      if (arg) EngineImpl::check_expression_depth(*arg, aloc);
    }
  }
}

// A fresh identifier is the prefix and a number: an identifier, so it is written unquoted.
std::string symbol_prefix_problem(const std::string& prefix) {
  if (prefix.empty() || !is_identifier(prefix) || (prefix[0] >= '0' && prefix[0] <= '9')) {
    return "the prefix of a fresh identifier must be a word of letters, digits and '_' "
           "starting with a letter, not '" +
           prefix + "'";
  }
  return {};
}

// A slot the records of an alternative show (UpdateMatch).
void mark_bound(CompiledUpdate::Branch& branch, int slot) {
  if (slot < 0) return;
  const auto s = static_cast<std::size_t>(slot);
  if (branch.bound.size() <= s) branch.bound.resize(s + 1, 0);
  branch.bound[s] = 1;
}

}  // namespace

SymbolId EngineImpl::fresh_symbol(const std::string& prefix) {
  std::uint64_t& n = fresh_counters_[prefix];
  while (true) {
    std::string name = prefix + std::to_string(++n);
    const SymbolId known = symbols_.find(name);
    if (!known.valid() || symbols_.is_provisional(known)) {
      const SymbolId id = symbols_.intern(name);  // claims a provisional one
      if (what_if_) what_if_->minted.push_back(id);
      return id;
    }
  }
}

Plan EngineImpl::compile_query(const std::vector<Literal>& conditions, SlotMap& slots,
                               std::vector<Term>& constants) {
  check_conditions(conditions, {});
  std::vector<int> positive_number;
  std::vector<int> negated_number;
  number_literals(conditions, positive_number, negated_number);
  for (const Literal& l : conditions) {
    for (const std::string& v : literal_variables(l)) slots.add(v);
  }
  PredicateCheckpoint checkpoint(*this);
  Planner planner(*this, conditions, slots, constants, false, {}, positive_number, negated_number);
  planner.create_indexes = false;  // a query runs once
  Plan plan = planner.plan(-1, {});
  checkpoint.commit();
  return plan;
}

CompiledUpdate::Branch EngineImpl::compile_branch(CompiledUpdate& u,
                                                  const std::vector<Literal>& conditions,
                                                  const std::vector<Action>& actions,
                                                  const std::vector<FreshId>& fresh,
                                                  const std::vector<std::string>& trigger_vars,
                                                  const SourceLocation& loc) {
  for (const Literal& l : conditions) {
    for (const std::string& v : literal_variables(l)) u.slots.add(v);
  }
  std::vector<int> positive_number;
  std::vector<int> negated_number;
  number_literals(conditions, positive_number, negated_number);
  Planner planner(*this, conditions, u.slots, u.constants, false, loc, positive_number,
                  negated_number);
  CompiledUpdate::Branch branch;
  branch.plan = planner.plan(-1, trigger_vars);
  if (actions.empty()) {
    throw RuleError("update rule '" + u.source.name + "' has no actions", loc);
  }
  for (const FreshId& f : fresh) {
    if (f.variable.empty() || planner.is_bound(f.variable) ||
        std::any_of(branch.fresh.begin(), branch.fresh.end(),
                    [&](const auto& b) { return u.slots.names[b.first] == f.variable; })) {
      throw RuleError("a fresh identifier needs a variable of its own, and " +
                          var_text(f.variable) + " already has a value here",
                      loc);
    }
    if (std::string problem = symbol_prefix_problem(f.prefix); !problem.empty()) {
      throw RuleError(problem, loc);
    }
    branch.fresh.emplace_back(u.slots.add(f.variable), f.prefix);
  }
  const auto is_fresh = [&](const std::string& v) {
    return std::any_of(branch.fresh.begin(), branch.fresh.end(),
                       [&](const auto& b) { return u.slots.names[b.first] == v; });
  };
  for (const Action& a : actions) {
    const SourceLocation& aloc = a.location.known() ? a.location : loc;
    CompiledAction ca;
    ca.kind = a.kind;
    try {
      ca.predicate = predicate(a.predicate, static_cast<int>(a.args.size()));
    } catch (const ArityError& e) {
      throw ArityError(e.detail(), aloc);
    }
    if (a.kind == Action::Kind::kAssert && pred(ca.predicate).deriving_rules > 0) {
      throw RuleError("update '" + u.source.name + "' asserts '" + a.predicate +
                          "', which a rule derives: a predicate is either asserted or derived",
                      aloc);
    }
    for (const std::optional<Expr>& arg : a.args) {
      if (!arg) {
        if (a.kind == Action::Kind::kAssert) {
          throw RuleError("an asserted fact cannot have a wildcard argument", aloc);
        }
        ca.args.emplace_back();
        ca.wildcard.push_back(true);
        continue;
      }
      auto lookup = [&](const std::string& v) {
        return planner.is_bound(v) || is_fresh(v) ? u.slots.find(v) : -1;
      };
      ca.args.push_back(compile(*arg, lookup, symbols_, builtins_, aloc));
      ca.wildcard.push_back(false);
    }
    if (!a.previous.empty()) {
      const int slot = planner.is_bound(a.previous) ? u.slots.find(a.previous) : -1;
      if (slot < 0 || a.kind != Action::Kind::kAssert || a.args.empty()) {
        throw RuleError("the old value " + var_text(a.previous) +
                            " of a relative change must be bound by the conditions",
                        aloc);
      }
      ca.previous_slot = slot;
    }
    // A forget with wildcards finds its premises through an index on the arguments it
    // names (the key of `forget block(?id, _, _)`), not by walking every fact.
    std::uint64_t mask = 0;
    for (std::size_t i = 0; i < ca.wildcard.size(); ++i) {
      if (!ca.wildcard[i]) mask |= std::uint64_t{1} << i;
    }
    const bool has_wildcard =
        std::find(ca.wildcard.begin(), ca.wildcard.end(), true) != ca.wildcard.end();
    if (a.kind == Action::Kind::kRetract && has_wildcard && mask != 0) {
      ca.index = ensure_index(ca.predicate, mask);
    }
    branch.actions.push_back(std::move(ca));
  }
  // What the records of this alternative show: the trigger's variables, its conditions'
  // and its fresh identifiers (the slot map is the update's, so sized at the end).
  for (const std::string& v : trigger_vars) mark_bound(branch, u.slots.find(v));
  // A variable only a negation names has no value in a match (the negation found nothing),
  // so it is not shown; one that another condition names is marked there.
  for (const Literal& l : conditions) {
    if (l.kind == Literal::Kind::kNegated) continue;
    for (const std::string& v : literal_variables(l)) mark_bound(branch, u.slots.find(v));
  }
  for (const auto& f : branch.fresh) mark_bound(branch, static_cast<int>(f.first));
  return branch;
}

UpdateRuleId EngineImpl::add_update_rule(const UpdateRule& source) {
  if (source.name.empty()) throw RuleError("an update rule needs a name", source.location);
  for (const CompiledUpdate& u : updates_) {
    if (u.alive && u.source.name == source.name) {
      throw RuleError("an update rule named '" + source.name + "' already exists", source.location);
    }
  }
  const SourceLocation& loc = source.location;
  if (std::string problem = predicate_name_problem(source.trigger.predicate); !problem.empty()) {
    throw RuleError(problem, source.trigger.location.known() ? source.trigger.location : loc);
  }
  check_conditions(source.conditions, loc);
  check_actions(source.actions, loc);
  for (const UpdateAlternative& alt : source.otherwise) {
    const SourceLocation& at = alt.location.known() ? alt.location : loc;
    check_conditions(alt.conditions, at);
    check_actions(alt.actions, at);
  }
  PredicateCheckpoint checkpoint(*this);
  CompiledUpdate u;
  u.id = UpdateRuleId(static_cast<UpdateRuleId::Underlying>(updates_.size()));
  u.source = source;
  try {
    u.trigger = predicate(source.trigger.predicate, static_cast<int>(source.trigger.args.size()));
  } catch (const ArityError& e) {
    throw ArityError(e.detail(), loc);
  }
  std::vector<std::string> trigger_vars;
  for (const PatternArg& a : source.trigger.args) {
    if (a.kind() == PatternArg::Kind::kConstant) {
      u.constants.push_back(to_term(a.constant_value(), symbols_));
      u.trigger_args.push_back(
          {ArgOp::Kind::kCheckConst, static_cast<std::uint32_t>(u.constants.size() - 1)});
    } else if (a.kind() == PatternArg::Kind::kWildcard) {
      u.trigger_args.push_back({ArgOp::Kind::kSkip, 0});
    } else {
      bool repeated = u.slots.find(a.variable_name()) >= 0;
      std::uint32_t s = u.slots.add(a.variable_name());
      u.trigger_args.push_back({repeated ? ArgOp::Kind::kCheckSlot : ArgOp::Kind::kBind, s});
      if (!repeated) trigger_vars.push_back(a.variable_name());
    }
  }
  u.branches.push_back(
      compile_branch(u, u.source.conditions, u.source.actions, u.source.fresh, trigger_vars, loc));
  for (const UpdateAlternative& alt : u.source.otherwise) {
    u.branches.push_back(compile_branch(u, alt.conditions, alt.actions, alt.fresh, trigger_vars,
                                        alt.location.known() ? alt.location : loc));
  }
  for (std::size_t b = 0; b < u.branches.size(); ++b) {
    auto info = std::make_shared<AlternativeInfo>();
    info->update = u.source.name;
    info->alternative = b;
    const SourceLocation& at = b == 0 ? loc : u.source.otherwise[b - 1].location;
    info->location = at.known() ? at : loc;
    info->slots = u.slots;
    info->bound = u.branches[b].bound;
    info->bound.resize(u.slots.names.size(), 0);
    info->from_event.assign(u.slots.names.size(), 0);
    for (const std::string& v : trigger_vars) {
      if (const int slot = u.slots.find(v); slot >= 0) {
        info->from_event[static_cast<std::size_t>(slot)] = 1;
      }
    }
    info->conditions = b == 0 ? u.source.conditions : u.source.otherwise[b - 1].conditions;
    // Tests, compiled with everything they name bound, so a record shows what each saw.
    const auto slot = [&](const std::string& v) { return info->slots.find(v); };
    for (std::size_t i = 0; i < info->conditions.size(); ++i) {
      const Literal& l = info->conditions[i];
      if (l.kind != Literal::Kind::kTest) continue;
      TestTrace trace;
      trace.literal = static_cast<std::uint32_t>(i);
      trace.whole = compile(l.expr, slot, symbols_, builtins_, info->location);
      if (l.expr.kind() == Expr::Kind::kCall) {
        for (const Expr& operand : l.expr.args()) {
          trace.operands.push_back(compile(operand, slot, symbols_, builtins_, info->location));
        }
      }
      info->tests.push_back(std::move(trace));
    }
    u.branches[b].info = std::move(info);
  }
  checkpoint.commit();
  updates_.push_back(std::move(u));
  return updates_.back().id;
}

}  // namespace scenekb::engine::internal
