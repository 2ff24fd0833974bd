#include "planner.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <tuple>

#include "join_cost.h"
#include "literal_variables.h"

namespace scenekb::engine::internal {

// Index masks have a bit per argument: 64-bit masks for at most Engine::kMaxArity = 64.
static_assert(Engine::kMaxArity <= 64);

Plan Planner::plan(int delta, const std::vector<std::string>& prebound) {
  delta_ = delta;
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
    // The scan expected to walk the fewest facts; then the most known arguments; then the
    // order written. In an empty KB (a rule file loaded before any fact) every estimate is
    // 0, so the order is the known arguments' and the author's.
    auto best = positives.begin();
    double best_cost = scan_cost(*best, others);
    for (auto it = std::next(positives.begin()); it != positives.end(); ++it) {
      const double cost = scan_cost(*it, others);
      if (cost < best_cost || (cost == best_cost && bound_args(*it) > bound_args(*best))) {
        best = it;
        best_cost = cost;
      }
    }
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
  for (const Step& s : plan.steps) {
    plan.stack_depth = std::max(plan.stack_depth, static_cast<std::size_t>(s.program.max_stack));
    for (const Band& b : s.bands) {
      for (const auto* side : {&b.lower, &b.upper}) {
        for (const BandBound& bound : *side) {
          plan.stack_depth =
              std::max({plan.stack_depth, static_cast<std::size_t>(bound.program.max_stack),
                        static_cast<std::size_t>(bound.magnitude.max_stack)});
        }
      }
    }
  }
  return plan;
}

bool Planner::is_bound(const std::string& v) const {
  int s = slots_.find(v);
  return s >= 0 && static_cast<std::size_t>(s) < bound_.size() &&
         bound_[static_cast<std::size_t>(s)];
}

int Planner::bound_args(std::uint32_t literal) const {
  int n = 0;
  for (const PatternArg& a : body_[literal].pattern.args) {
    if (a.kind() == PatternArg::Kind::kConstant ||
        (a.kind() == PatternArg::Kind::kVariable && is_bound(a.variable_name()))) {
      ++n;
    }
  }
  return n;
}

double Planner::scan_cost(std::uint32_t literal, const std::vector<std::uint32_t>& pending) {
  const Pattern& p = body_[literal].pattern;
  ScanShape shape;
  shape.predicate = p.predicate;
  shape.arity = static_cast<int>(p.args.size());
  std::vector<Term> constants(p.args.size());
  bool only_constants = true;
  for (std::size_t i = 0; i < p.args.size(); ++i) {
    const PatternArg& a = p.args[i];
    if (a.kind() == PatternArg::Kind::kConstant) {
      shape.known |= std::uint64_t{1} << i;
      constants[i] = to_term(a.constant_value(), engine_.symbols_);
    } else if (a.kind() == PatternArg::Kind::kVariable && is_bound(a.variable_name())) {
      shape.known |= std::uint64_t{1} << i;
      only_constants = false;
    }
  }
  if (shape.known != 0 && only_constants) shape.constant_args = std::span<const Term>(constants);
  shape.banded = shape.known == 0 && would_band(p, pending);
  return estimated_scan_rows(engine_, shape);
}

bool Planner::pays(const BandSpec& spec) const {
  if (delta_ >= 0 || !derive_) return true;
  std::vector<std::string> bound_vars;
  if (spec.lower) collect_variables(*spec.lower, bound_vars);
  if (spec.upper) collect_variables(*spec.upper, bound_vars);
  return !bound_vars.empty();
}

bool Planner::would_band(const Pattern& p, const std::vector<std::uint32_t>& pending) const {
  auto fresh = [&](const std::string& v) {
    return !is_bound(v) && std::any_of(p.args.begin(), p.args.end(), [&](const PatternArg& a) {
      return a.kind() == PatternArg::Kind::kVariable && a.variable_name() == v;
    });
  };
  auto known = [&](const std::string& v) { return is_bound(v); };
  for (std::uint32_t literal : pending) {
    const Literal& test = body_[literal];
    if (test.kind != Literal::Kind::kTest) continue;
    for (const BandSpec& spec : extract_bands(test.expr, fresh, known)) {
      if (pays(spec)) return true;
    }
  }
  return false;
}

std::uint32_t Planner::constant(const Constant& c) {
  Term t = to_term(c, engine_.symbols_);
  auto it = std::find(constants_.begin(), constants_.end(), t);
  if (it != constants_.end()) return static_cast<std::uint32_t>(it - constants_.begin());
  constants_.push_back(t);
  return static_cast<std::uint32_t>(constants_.size() - 1);
}

std::vector<ArgOp> Planner::pattern_ops(const Pattern& p, std::uint64_t* key_mask,
                                        std::vector<ArgOp>* key) {
  std::vector<ArgOp> ops;
  std::uint64_t mask = 0;
  std::vector<std::uint32_t> newly_bound;
  for (std::size_t i = 0; i < p.args.size(); ++i) {
    const PatternArg& a = p.args[i];
    ArgOp op;
    if (a.kind() == PatternArg::Kind::kConstant) {
      op = {ArgOp::Kind::kCheckConst, constant(a.constant_value())};
      mask |= std::uint64_t{1} << i;
    } else if (a.kind() == PatternArg::Kind::kWildcard) {
      op = {ArgOp::Kind::kSkip, 0};
    } else {
      std::uint32_t s = slots_.add(a.variable_name());
      if (s >= bound_.size()) bound_.resize(s + 1, 0);
      if (bound_[s]) {
        op = {ArgOp::Kind::kCheckSlot, s};
        // Only variables bound before this pattern can be index keys.
        if (std::find(newly_bound.begin(), newly_bound.end(), s) == newly_bound.end()) {
          mask |= std::uint64_t{1} << i;
        }
      } else {
        op = {ArgOp::Kind::kBind, s};
        bound_[s] = 1;
        newly_bound.push_back(s);
      }
    }
    ops.push_back(op);
    if (key != nullptr && ((mask >> i) & 1U) != 0) key->push_back(op);
  }
  if (key_mask != nullptr) *key_mask = mask;
  return ops;
}

int Planner::index_for(PredicateId predicate, std::uint64_t mask, std::size_t arity) {
  if (mask == 0) return Step::kScanAll;
  if (std::popcount(mask) == static_cast<int>(arity)) return Step::kProbeAtom;
  if (create_indexes) return engine_.ensure_index(predicate, mask);
  const PredicateData& p = engine_.pred(predicate);
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    if (p.indexes[i].mask == mask) return static_cast<int>(i);
  }
  return Step::kScanAll;  // the scan checks every argument anyway
}

void Planner::emit_scan(std::uint32_t literal, Plan& plan,
                        const std::vector<std::uint32_t>& pending) {
  const Literal& l = body_[literal];
  Step step;
  step.kind = Step::Kind::kScan;
  step.literal = literal;
  step.predicate = resolve(l.pattern, where(l, fallback_));
  const std::vector<char> bound_before = bound_;
  std::uint64_t mask = 0;
  step.args = pattern_ops(l.pattern, &mask, &step.key);
  step.index = index_for(step.predicate, mask, step.args.size());
  step.position = positive_number_[literal];
  if (step.index < 0) add_bands(step, pending, bound_before);
  plan.steps.push_back(std::move(step));
}

void Planner::add_bands(Step& step, const std::vector<std::uint32_t>& pending,
                        const std::vector<char>& bound_before) {
  auto known = [&](const std::string& v) {
    int s = slots_.find(v);
    return s >= 0 && static_cast<std::size_t>(s) < bound_before.size() &&
           bound_before[static_cast<std::size_t>(s)];
  };
  // The argument each variable this scan binds is first bound at.
  auto argument_of = [&](const std::string& v) -> int {
    for (std::uint32_t arg = 0; arg < step.args.size(); ++arg) {
      const ArgOp& op = step.args[arg];
      if (op.kind == ArgOp::Kind::kBind && slots_.names[op.value] == v)
        return static_cast<int>(arg);
    }
    return -1;
  };
  auto fresh = [&](const std::string& v) { return argument_of(v) >= 0; };
  auto lookup = [&](const std::string& v) { return known(v) ? slots_.find(v) : -1; };
  for (std::uint32_t literal : pending) {
    const Literal& test = body_[literal];
    if (test.kind != Literal::Kind::kTest) continue;
    std::vector<std::string> vars;
    collect_variables(test.expr, vars);
    if (!std::all_of(vars.begin(), vars.end(), [&](auto& x) { return is_bound(x); })) continue;
    const SourceLocation& loc = where(test, fallback_);
    for (const BandSpec& spec : extract_bands(test.expr, fresh, known)) {
      if (!pays(spec)) continue;
      RangeKey key;
      for (const auto& [v, k] : spec.key.terms) {
        key.terms.emplace_back(static_cast<std::uint32_t>(argument_of(v)), k);
      }
      std::sort(key.terms.begin(), key.terms.end());
      const int range = create_indexes ? engine_.ensure_range(step.predicate, key)
                                       : existing_range(step.predicate, key);
      if (range < 0) continue;
      auto band = std::find_if(step.bands.begin(), step.bands.end(),
                               [&](const Band& b) { return b.range == range; });
      if (band == step.bands.end()) {
        band = step.bands.insert(step.bands.end(), Band{});
        band->range = range;
      }
      if (std::find(band->tests.begin(), band->tests.end(), literal) == band->tests.end()) {
        band->tests.push_back(literal);
      }
      auto compiled = [&](const Expr& e) {
        BandBound b{compile(e, lookup, engine_.symbols_, engine_.builtins_, loc),
                    LinearForm::of(e, lookup),
                    {}};
        if (!b.linear) {
          b.magnitude = compile(magnitude(e), lookup, engine_.symbols_, engine_.builtins_, loc);
        }
        return b;
      };
      if (spec.lower) band->lower.push_back(compiled(*spec.lower));
      if (spec.upper) band->upper.push_back(compiled(*spec.upper));
    }
  }
  add_grid(step);
}

void Planner::add_grid(Step& step) {
  // The narrowest constant width between a lower and an upper bound of the band (two tests
  // may bound one key); 0 if none. The scan's rectangle is whatever all the bounds give: the
  // width only sizes the cells.
  auto width = [](const Band& b) {
    double best = 0;
    for (const BandBound& l : b.lower) {
      for (const BandBound& u : b.upper) {
        if (!l.linear || !u.linear || l.linear->terms != u.linear->terms) continue;
        const double w = u.linear->constant - l.linear->constant;
        if (std::isfinite(w) && w / 2 > 0 && (best == 0 || w < best)) best = w;
      }
    }
    return best;  // half of it is a cell's size
  };
  const PredicateData& p = engine_.pred(step.predicate);
  auto key = [&](const Band& b) -> const RangeKey& {
    return p.ranges[static_cast<std::size_t>(b.range)].key;
  };
  // How many cells wide the facts spread along a band's key now: a grid pays along keys the
  // facts spread over (a table's x and y), not along one they share (the height of the
  // blocks on it). With no facts yet, arguments before computed keys, then the widest bands:
  // a tolerance as tight as a contact's is usually on what the facts share, a reach on what
  // they spread over. Replanning as facts arrive chooses again.
  auto spread = [&](const Band& b, double w) {
    double lo = 0;
    double hi = 0;
    if (!p.ranges[static_cast<std::size_t>(b.range)].extent(lo, hi)) return 0.0;
    return (hi - lo) / w;
  };
  std::tuple<double, int, double> best{-1, 0, 0};
  std::optional<GridCells> chosen;
  for (std::uint32_t x = 0; x < step.bands.size(); ++x) {
    const double wx = width(step.bands[x]);
    if (wx == 0) continue;
    for (std::uint32_t y = x + 1; y < step.bands.size(); ++y) {
      const double wy = width(step.bands[y]);
      if (wy == 0) continue;
      const std::tuple<double, int, double> score{
          spread(step.bands[x], wx) * spread(step.bands[y], wy),
          static_cast<int>(key(step.bands[x]).is_argument()) +
              static_cast<int>(key(step.bands[y]).is_argument()),
          wx * wy};
      GridCells cells{key(step.bands[x]), key(step.bands[y]), wx / 2, wy / 2};
      // Plans that make no index take a grid that exists, whatever its cells.
      if (score <= best || (!create_indexes && existing_grid(step.predicate, cells) < 0)) {
        continue;
      }
      best = score;
      chosen = cells;
      step.grid_x_band = x;
      step.grid_y_band = y;
    }
  }
  if (!chosen) return;
  step.grid = create_indexes ? engine_.ensure_grid(step.predicate, *chosen)
                             : existing_grid(step.predicate, *chosen);
}

int Planner::existing_grid(PredicateId predicate, const GridCells& cells) const {
  const PredicateData& p = engine_.pred(predicate);
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    const std::optional<GridCells>& g = p.indexes[i].grid;
    if (g && g->x == cells.x && g->y == cells.y) return static_cast<int>(i);
  }
  return -1;
}

void Planner::emit_ready(std::vector<std::uint32_t>& others, Plan& plan) {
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

bool Planner::try_emit(std::uint32_t literal, Plan& plan) {
  const Literal& l = body_[literal];
  const SourceLocation& loc = where(l, fallback_);
  auto lookup = [&](const std::string& v) { return is_bound(v) ? slots_.find(v) : -1; };
  switch (l.kind) {
    case Literal::Kind::kPositive:
      return false;
    case Literal::Kind::kAggregate:
      throw RuleError("aggregates are allowed in rules only, not in queries or updates", loc);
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
      step.shaped = ShapedTest::recognise(l.expr, lookup, engine_.symbols_);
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
        step.program = compile(equal(Expr::variable(l.variable), l.expr), lookup, engine_.symbols_,
                               engine_.builtins_, loc);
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
      std::uint64_t mask = 0;
      step.args = pattern_ops(l.pattern, &mask, &step.key);
      bound_ = saved;
      bound_.resize(slots_.names.size(), 0);
      step.index = index_for(step.predicate, mask, step.args.size());
      step.position = derive_ ? negated_number_[literal] : -1;
      plan.steps.push_back(std::move(step));
      return true;
    }
  }
  return false;
}

int Planner::existing_range(PredicateId predicate, const RangeKey& key) const {
  const PredicateData& p = engine_.pred(predicate);
  for (std::size_t i = 0; i < p.ranges.size(); ++i) {
    if (p.ranges[i].key == key) return static_cast<int>(i);
  }
  return -1;
}

bool Planner::bound_elsewhere(const std::string& v, std::uint32_t except) const {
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

PredicateId Planner::resolve(const Pattern& p, const SourceLocation& loc) {
  try {
    return engine_.predicate(p.predicate, static_cast<int>(p.args.size()));
  } catch (const ArityError& e) {
    throw ArityError(e.detail(), loc);
  }
}

}  // namespace scenekb::engine::internal
