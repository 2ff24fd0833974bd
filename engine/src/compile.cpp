// Compiling rules: variables to slots, negations with local variables to auxiliary rules, and a
// join plan per positive pattern (the semi-naive "delta" plans) plus a full plan.
#include <algorithm>
#include <set>

#include "bands.h"
#include "engine_impl.h"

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

constexpr int kMaxArity = 32;  // index masks are 32-bit

void pattern_variables(const Pattern& p, std::vector<std::string>& out) {
  for (const PatternArg& a : p.args) {
    if (a.kind() == PatternArg::Kind::kVariable &&
        std::find(out.begin(), out.end(), a.variable_name()) == out.end()) {
      out.push_back(a.variable_name());
    }
  }
}

std::vector<std::string> literal_variables(const Literal& l) {
  std::vector<std::string> vars;
  switch (l.kind) {
    case Literal::Kind::kPositive:
    case Literal::Kind::kNegated:
      pattern_variables(l.pattern, vars);
      break;
    case Literal::Kind::kTest:
      collect_variables(l.expr, vars);
      break;
    case Literal::Kind::kAssign:
      collect_variables(l.expr, vars);
      if (std::find(vars.begin(), vars.end(), l.variable) == vars.end()) vars.push_back(l.variable);
      break;
  }
  return vars;
}

const SourceLocation& where(const Literal& l, const SourceLocation& fallback) {
  if (l.location.known()) return l.location;
  if (l.pattern.location.known()) return l.pattern.location;
  return fallback;
}

std::string var_text(const std::string& name) { return (name.starts_with("?") ? "" : "?") + name; }

/// Plans one conjunction. Derive mode records negated atoms for the out-list (their variables
/// must all be bound); query mode checks negations against the facts that are IN now.
class Planner {
 public:
  Planner(EngineImpl& engine, const std::vector<Literal>& body, SlotMap& slots,
          std::vector<Term>& constants, bool derive, const SourceLocation& fallback,
          const std::vector<int>& positive_number, const std::vector<int>& negated_number)
      : engine_(engine),
        body_(body),
        slots_(slots),
        constants_(constants),
        derive_(derive),
        fallback_(fallback),
        positive_number_(positive_number),
        negated_number_(negated_number) {}

  /// `delta` is the literal the plan starts from (-1: none); `prebound` are bound on entry.
  Plan plan(int delta, const std::vector<std::string>& prebound) {
    Plan plan;
    bound_.assign(slots_.names.size(), 0);
    for (const std::string& v : prebound) bound_[slots_.add(v)] = 1;
    std::vector<std::uint32_t> positives;
    std::vector<std::uint32_t> others;
    for (std::uint32_t i = 0; i < body_.size(); ++i) {
      if (static_cast<int>(i) == delta) continue;
      (body_[i].kind == Literal::Kind::kPositive ? positives : others).push_back(i);
    }
    if (delta >= 0) {
      plan.delta_position = positive_number_[static_cast<std::size_t>(delta)];
      plan.delta_args = pattern_ops(body_[static_cast<std::size_t>(delta)].pattern, nullptr);
    }
    while (true) {
      emit_ready(others, plan);
      if (positives.empty()) break;
      auto best = std::max_element(positives.begin(), positives.end(),
                                   [&](std::uint32_t a, std::uint32_t b) {
                                     return bound_args(a) < bound_args(b);  // first max wins
                                   });
      emit_scan(*best, plan, others);
      positives.erase(best);
    }
    if (!others.empty()) {
      const Literal& l = body_[others.front()];
      for (const std::string& v : literal_variables(l)) {
        if (!is_bound(v) && !(l.kind == Literal::Kind::kAssign && v == l.variable)) {
          throw RuleError("variable " + var_text(v) + " is not bound by any positive condition",
                          where(l, fallback_));
        }
      }
      throw RuleError("condition cannot be evaluated", where(l, fallback_));
    }
    return plan;
  }

  bool is_bound(const std::string& v) const {
    int s = slots_.find(v);
    return s >= 0 && static_cast<std::size_t>(s) < bound_.size() &&
           bound_[static_cast<std::size_t>(s)];
  }

 private:
  int bound_args(std::uint32_t literal) const {
    int n = 0;
    for (const PatternArg& a : body_[literal].pattern.args) {
      if (a.kind() == PatternArg::Kind::kConstant ||
          (a.kind() == PatternArg::Kind::kVariable && is_bound(a.variable_name()))) {
        ++n;
      }
    }
    return n;
  }

  std::uint32_t constant(const Constant& c) {
    Term t = to_term(c, engine_.symbols_);
    auto it = std::find(constants_.begin(), constants_.end(), t);
    if (it != constants_.end()) return static_cast<std::uint32_t>(it - constants_.begin());
    constants_.push_back(t);
    return static_cast<std::uint32_t>(constants_.size() - 1);
  }

  /// Ops for matching a fact against `p`; binds new variables. If `key` is given, fills it with
  /// the ops of the arguments known before the match and returns their mask in *key_mask.
  std::vector<ArgOp> pattern_ops(const Pattern& p, std::uint32_t* key_mask,
                                 std::vector<ArgOp>* key = nullptr) {
    std::vector<ArgOp> ops;
    std::uint32_t mask = 0;
    std::vector<std::uint32_t> newly_bound;
    for (std::size_t i = 0; i < p.args.size(); ++i) {
      const PatternArg& a = p.args[i];
      ArgOp op;
      if (a.kind() == PatternArg::Kind::kConstant) {
        op = {ArgOp::Kind::kCheckConst, constant(a.constant_value())};
        mask |= 1U << i;
      } else if (a.kind() == PatternArg::Kind::kWildcard) {
        op = {ArgOp::Kind::kSkip, 0};
      } else {
        std::uint32_t s = slots_.add(a.variable_name());
        if (s >= bound_.size()) bound_.resize(s + 1, 0);
        if (bound_[s]) {
          op = {ArgOp::Kind::kCheckSlot, s};
          // Only variables bound before this pattern can be index keys.
          if (std::find(newly_bound.begin(), newly_bound.end(), s) == newly_bound.end()) {
            mask |= 1U << i;
          }
        } else {
          op = {ArgOp::Kind::kBind, s};
          bound_[s] = 1;
          newly_bound.push_back(s);
        }
      }
      ops.push_back(op);
      if (key != nullptr && ((mask >> i) & 1U)) key->push_back(op);
    }
    if (key_mask != nullptr) *key_mask = mask;
    return ops;
  }

  void emit_scan(std::uint32_t literal, Plan& plan, const std::vector<std::uint32_t>& pending) {
    const Literal& l = body_[literal];
    Step step;
    step.kind = Step::Kind::kScan;
    step.literal = literal;
    step.predicate = resolve(l.pattern, where(l, fallback_));
    const std::vector<char> bound_before = bound_;
    std::uint32_t mask = 0;
    step.args = pattern_ops(l.pattern, &mask, &step.key);
    step.index = mask == 0 ? -1 : engine_.ensure_index(step.predicate, mask);
    step.position = positive_number_[literal];
    if (step.index < 0) add_bands(step, pending, bound_before);
    plan.steps.push_back(std::move(step));
  }

  // For each variable this scan binds, the bounds that pending tests put on it.
  void add_bands(Step& step, const std::vector<std::uint32_t>& pending,
                 const std::vector<char>& bound_before) {
    auto known = [&](const std::string& v) {
      int s = slots_.find(v);
      return s >= 0 && static_cast<std::size_t>(s) < bound_before.size() &&
             bound_before[static_cast<std::size_t>(s)];
    };
    auto lookup = [&](const std::string& v) { return known(v) ? slots_.find(v) : -1; };
    for (std::uint32_t arg = 0; arg < step.args.size(); ++arg) {
      if (step.args[arg].kind != ArgOp::Kind::kBind) continue;
      const std::string& v = slots_.names[step.args[arg].value];
      for (std::uint32_t literal : pending) {
        const Literal& test = body_[literal];
        if (test.kind != Literal::Kind::kTest) continue;
        std::vector<std::string> vars;
        collect_variables(test.expr, vars);
        if (!std::all_of(vars.begin(), vars.end(), [&](auto& x) { return is_bound(x); })) continue;
        for (const BandSpec& spec : extract_bands(test.expr, v, known)) {
          Band band;
          band.range = engine_.ensure_range(step.predicate, arg);
          const SourceLocation& loc = where(test, fallback_);
          if (spec.lower) {
            band.has_lower = true;
            band.lower = compile(*spec.lower, lookup, engine_.symbols_, engine_.builtins_, loc);
          }
          if (spec.upper) {
            band.has_upper = true;
            band.upper = compile(*spec.upper, lookup, engine_.symbols_, engine_.builtins_, loc);
          }
          step.bands.push_back(std::move(band));
        }
      }
    }
  }

  // Emits every test, assignment and negation whose variables are bound, until none is left
  // that can be.
  void emit_ready(std::vector<std::uint32_t>& others, Plan& plan) {
    bool progress = true;
    while (progress) {
      progress = false;
      for (auto it = others.begin(); it != others.end();) {
        if (try_emit(*it, plan)) {
          it = others.erase(it);
          progress = true;
        } else {
          ++it;
        }
      }
    }
  }

  bool try_emit(std::uint32_t literal, Plan& plan) {
    const Literal& l = body_[literal];
    const SourceLocation& loc = where(l, fallback_);
    auto lookup = [&](const std::string& v) { return is_bound(v) ? slots_.find(v) : -1; };
    switch (l.kind) {
      case Literal::Kind::kPositive:
        return false;
      case Literal::Kind::kTest: {
        std::vector<std::string> vars;
        collect_variables(l.expr, vars);
        if (!std::all_of(vars.begin(), vars.end(), [&](auto& v) { return is_bound(v); })) {
          return false;
        }
        Step step;
        step.kind = Step::Kind::kTest;
        step.literal = literal;
        step.program = compile(l.expr, lookup, engine_.symbols_, engine_.builtins_, loc);
        plan.steps.push_back(std::move(step));
        return true;
      }
      case Literal::Kind::kAssign: {
        std::vector<std::string> vars;
        collect_variables(l.expr, vars);
        if (!std::all_of(vars.begin(), vars.end(), [&](auto& v) { return is_bound(v); })) {
          return false;
        }
        Step step;
        step.literal = literal;
        if (is_bound(l.variable)) {
          step.kind = Step::Kind::kTest;
          step.program = compile(equal(Expr::variable(l.variable), l.expr), lookup,
                                 engine_.symbols_, engine_.builtins_, loc);
        } else {
          step.kind = Step::Kind::kAssign;
          step.program = compile(l.expr, lookup, engine_.symbols_, engine_.builtins_, loc);
          step.slot = slots_.add(l.variable);
          if (step.slot >= bound_.size()) bound_.resize(step.slot + 1, 0);
          bound_[step.slot] = 1;
        }
        plan.steps.push_back(std::move(step));
        return true;
      }
      case Literal::Kind::kNegated: {
        // Wait until every variable that some other condition binds is bound; the rest are
        // local to the negation (only possible in query mode: derive mode rewrote them).
        for (const PatternArg& a : l.pattern.args) {
          if (a.kind() != PatternArg::Kind::kVariable || is_bound(a.variable_name())) continue;
          if (bound_elsewhere(a.variable_name(), literal)) return false;
          if (derive_) {
            throw RuleError(
                "variable " + var_text(a.variable_name()) + " in a negated condition is not bound",
                loc);
          }
        }
        Step step;
        step.kind = Step::Kind::kNegation;
        step.literal = literal;
        step.predicate = resolve(l.pattern, loc);
        // Local variables bind scratch slots inside the negation; undo that afterwards so the
        // rest of the plan does not see them as bound.
        std::vector<char> saved = bound_;
        std::uint32_t mask = 0;
        step.args = pattern_ops(l.pattern, &mask, &step.key);
        bound_ = saved;
        bound_.resize(slots_.names.size(), 0);
        step.index = mask == 0 ? -1 : engine_.ensure_index(step.predicate, mask);
        step.position = derive_ ? negated_number_[literal] : -1;
        plan.steps.push_back(std::move(step));
        return true;
      }
    }
    return false;
  }

  bool bound_elsewhere(const std::string& v, std::uint32_t except) const {
    for (std::uint32_t i = 0; i < body_.size(); ++i) {
      if (i == except) continue;
      const Literal& l = body_[i];
      if (l.kind == Literal::Kind::kPositive) {
        for (const PatternArg& a : l.pattern.args) {
          if (a.kind() == PatternArg::Kind::kVariable && a.variable_name() == v) return true;
        }
      } else if (l.kind == Literal::Kind::kAssign && l.variable == v) {
        return true;
      }
    }
    return false;
  }

  PredicateId resolve(const Pattern& p, const SourceLocation& loc) {
    if (p.args.size() > static_cast<std::size_t>(kMaxArity)) {
      throw RuleError("predicate '" + p.predicate + "' has more than 32 arguments", loc);
    }
    try {
      return engine_.predicate(p.predicate, static_cast<int>(p.args.size()));
    } catch (const ArityError& e) {
      throw ArityError(e.detail(), loc);
    }
  }

  EngineImpl& engine_;
  const std::vector<Literal>& body_;
  SlotMap& slots_;
  std::vector<Term>& constants_;
  bool derive_;
  const SourceLocation& fallback_;
  const std::vector<int>& positive_number_;
  const std::vector<int>& negated_number_;
  std::vector<char> bound_;
};

/// Variables bound by a positive condition or an assignment of `body`.
std::set<std::string> binding_variables(const std::vector<Literal>& body) {
  std::set<std::string> out;
  for (const Literal& l : body) {
    if (l.kind == Literal::Kind::kPositive) {
      for (const PatternArg& a : l.pattern.args) {
        if (a.kind() == PatternArg::Kind::kVariable) out.insert(a.variable_name());
      }
    } else if (l.kind == Literal::Kind::kAssign) {
      out.insert(l.variable);
    }
  }
  return out;
}

void number_literals(const std::vector<Literal>& body, std::vector<int>& positive,
                     std::vector<int>& negated) {
  positive.assign(body.size(), -1);
  negated.assign(body.size(), -1);
  int p = 0;
  int n = 0;
  for (std::size_t i = 0; i < body.size(); ++i) {
    if (body[i].kind == Literal::Kind::kPositive) positive[i] = p++;
    if (body[i].kind == Literal::Kind::kNegated) negated[i] = n++;
  }
}

// Restores the predicate table if compilation throws, so a rejected rule leaves no trace.
class PredicateCheckpoint {
 public:
  explicit PredicateCheckpoint(EngineImpl& engine)
      : engine_(engine), size_(engine.predicates_.size()) {}
  ~PredicateCheckpoint() {
    if (committed_) return;
    while (engine_.predicates_.size() > size_) {
      engine_.predicate_ids_.erase(engine_.predicates_.back().name);
      engine_.predicates_.pop_back();
    }
  }
  PredicateCheckpoint(const PredicateCheckpoint&) = delete;
  PredicateCheckpoint& operator=(const PredicateCheckpoint&) = delete;
  void commit() { committed_ = true; }

 private:
  EngineImpl& engine_;
  std::size_t size_;
  bool committed_ = false;
};

}  // namespace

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
  // Variables local to a written negation get slots after the derivation's, for why_not only.
  for (const Literal& l : written.body) {
    for (const std::string& v : literal_variables(l)) rule.slots.add(v);
  }
  Planner query(engine, written.body, rule.slots, rule.constants, false, loc, positive_number,
                negated_number);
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
    r.head = {"__some:" + rule.name + "#" + std::to_string(i), outer, r.location};
    l.pattern = r.head;
    aux.push_back(std::move(r));
  }
  return aux;
}

}  // namespace

RuleId EngineImpl::add_rule(const Rule& source, ChangeSet& changes) {
  if (source.name.empty()) throw RuleError("a rule needs a name", source.location);
  for (const CompiledRule& r : rules_) {
    if (r.alive && !r.auxiliary && r.source.name == source.name) {
      throw RuleError("a rule named '" + source.name + "' already exists", source.location);
    }
  }
  if (source.body.empty()) {
    throw RuleError("rule '" + source.name + "' has no conditions", source.location);
  }
  PredicateCheckpoint checkpoint(*this);
  Rule main = source;
  std::vector<Rule> aux = split_negations(main);
  const std::size_t first = rules_.size();
  std::vector<CompiledRule> compiled;
  for (std::size_t i = 0; i < aux.size(); ++i) {
    compiled.push_back(
        compile_rule(*this, aux[i], aux[i], RuleId(static_cast<RuleId::Underlying>(first + i))));
    compiled.back().auxiliary = true;
  }
  const RuleId id(static_cast<RuleId::Underlying>(first + aux.size()));
  compiled.push_back(compile_rule(*this, main, source, id));
  for (std::size_t i = 0; i + 1 < compiled.size(); ++i) compiled[i].parent = id;
  for (CompiledRule& r : compiled) rules_.push_back(std::move(r));
  try {
    stratify();
  } catch (...) {
    rules_.resize(first);
    stratify();  // the previous rule set was stratified
    throw;
  }
  checkpoint.commit();
  for (std::size_t r = first; r < rules_.size(); ++r) {
    CompiledRule& rule = rules_[r];
    for (std::size_t pos = 0; pos < rule.positive.size(); ++pos) {
      pred(rule.positive[pos]).triggers.push_back({rule.id, static_cast<int>(pos)});
    }
  }
  stratify();  // recompute trigger strata with the triggers in place
  begin_operation();
  for (std::size_t r = first; r < rules_.size(); ++r) {
    match_full(RuleId(static_cast<RuleId::Underlying>(r)));
  }
  propagate();
  changes = finish_operation();
  return id;
}

ChangeSet EngineImpl::remove_rule(RuleId id) {
  if (id.value() >= rules_.size() || !rules_[id.value()].alive || rules_[id.value()].auxiliary) {
    throw RuleError("no such rule");
  }
  std::vector<RuleId> doomed;
  for (const CompiledRule& r : rules_) {
    if (r.alive && (r.id == id || (r.auxiliary && r.parent == id))) doomed.push_back(r.id);
  }
  begin_operation();
  for (RuleId r : doomed) {
    rules_[r.value()].alive = false;
    for (PredicateData& p : predicates_) {
      std::erase_if(p.triggers, [&](const Trigger& t) { return t.rule == r; });
    }
  }
  for (std::size_t j = 0; j < justs_.size(); ++j) {
    Justification& just = justs_[j];
    if (!just.alive || std::find(doomed.begin(), doomed.end(), just.rule) == doomed.end()) continue;
    FactId head = just.head;
    delete_justification(JustificationId(static_cast<JustificationId::Underlying>(j)));
    note_loss_candidate(head);
  }
  stratify();
  propagate();
  return finish_operation();
}

Plan EngineImpl::compile_query(const std::vector<Literal>& conditions, SlotMap& slots,
                               std::vector<Term>& constants) {
  std::vector<int> positive_number;
  std::vector<int> negated_number;
  number_literals(conditions, positive_number, negated_number);
  for (const Literal& l : conditions) {
    for (const std::string& v : literal_variables(l)) slots.add(v);
  }
  PredicateCheckpoint checkpoint(*this);
  Planner planner(*this, conditions, slots, constants, false, {}, positive_number, negated_number);
  Plan plan = planner.plan(-1, {});
  checkpoint.commit();
  return plan;
}

UpdateRuleId EngineImpl::add_update_rule(const UpdateRule& source) {
  if (source.name.empty()) throw RuleError("an update rule needs a name", source.location);
  for (const CompiledUpdate& u : updates_) {
    if (u.alive && u.source.name == source.name) {
      throw RuleError("an update rule named '" + source.name + "' already exists", source.location);
    }
  }
  const SourceLocation& loc = source.location;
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
  for (const Literal& l : source.conditions) {
    for (const std::string& v : literal_variables(l)) u.slots.add(v);
  }
  std::vector<int> positive_number;
  std::vector<int> negated_number;
  number_literals(source.conditions, positive_number, negated_number);
  Planner planner(*this, source.conditions, u.slots, u.constants, false, loc, positive_number,
                  negated_number);
  u.plan = planner.plan(-1, trigger_vars);
  if (source.actions.empty()) {
    throw RuleError("update rule '" + source.name + "' has no actions", loc);
  }
  for (const Action& a : source.actions) {
    const SourceLocation& aloc = a.location.known() ? a.location : loc;
    CompiledAction ca;
    ca.kind = a.kind;
    try {
      ca.predicate = predicate(a.predicate, static_cast<int>(a.args.size()));
    } catch (const ArityError& e) {
      throw ArityError(e.detail(), aloc);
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
        return planner.is_bound(v) ? u.slots.find(v) : -1;
      };
      ca.args.push_back(compile(*arg, lookup, symbols_, builtins_, aloc));
      ca.wildcard.push_back(false);
    }
    u.actions.push_back(std::move(ca));
  }
  checkpoint.commit();
  updates_.push_back(std::move(u));
  return updates_.back().id;
}

}  // namespace scenekb::engine::internal
