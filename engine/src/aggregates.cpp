// Aggregates: `?n = count(...)`, `?d = min(?x | ...)`, `?o = argmin(?o, ?d | ...)`.
//
// A rule with an aggregate condition is compiled into three parts:
//  - an auxiliary rule that derives each solution of the aggregate's conditions as a
//    *contributor* fact: the group's values first, then the solution's other values (and the
//    aggregated value, when it is an expression);
//  - a *result* predicate, one fact per group (the group's values, then the result), whose
//    single justification lists every contributor of the group as its in-list;
//  - the rule itself, with the aggregate replaced by a pattern on the result predicate.
// The result predicate sits in a stratum above its contributors (the rule that "derives" it
// negates them, for the stratification), so when its stratum is propagated every contributor
// is final. refresh_aggregates() then recomputes the groups whose contributors went IN or OUT
// in this operation and swaps their justifications: truth maintenance does the rest (a
// result that changes value takes what followed from it along, a contributor that goes OUT
// takes the justification that lists it). A refresh costs O(g log g) for a group of g
// contributors, and only changed groups are refreshed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

#include "aggregates.h"
#include "literal_variables.h"
#include "store_inline.h"
#include "text.h"

namespace scenekb::engine::internal {

int compare_terms(Term a, Term b, const SymbolTable& symbols) {
  if (a.is_number() && b.is_number()) {
    // long double holds every int64 exactly (x86's 64-bit mantissa), so 2^53 + 1 and 2^53
    // are told apart as `==` tells them apart.
    const auto value = [](Term t) {
      return t.is_int() ? static_cast<long double>(t.as_int())
                        : static_cast<long double>(t.as_float());
    };
    const long double x = value(a);
    const long double y = value(b);
    return x < y ? -1 : (x > y ? 1 : 0);
  }
  if (a.is_number() != b.is_number()) return a.is_number() ? -1 : 1;
  const int c = symbols.name(a.as_symbol()).compare(symbols.name(b.as_symbol()));
  return c < 0 ? -1 : (c > 0 ? 1 : 0);
}

int compare_exactly(Term a, Term b, const SymbolTable& symbols) {
  const int c = compare_terms(a, b, symbols);
  if (c != 0 || a.kind() == b.kind()) return c;
  return a.is_int() ? -1 : 1;  // 1 before 1.0: a total order on distinct terms
}

namespace {

std::vector<std::string> expression_variables(const Expr& e) {
  std::vector<std::string> out;
  collect_variables(e, out);
  return out;
}

void add_unique(std::vector<std::string>& to, const std::vector<std::string>& from) {
  for (const std::string& v : from) {
    if (std::find(to.begin(), to.end(), v) == to.end()) to.push_back(v);
  }
}

}  // namespace

std::vector<SplitAggregate> split_aggregates(Rule& rule) {
  std::vector<SplitAggregate> out;
  for (std::size_t i = 0; i < rule.body.size(); ++i) {
    if (rule.body[i].kind != Literal::Kind::kAggregate) continue;
    const Literal& literal = rule.body[i];
    const SourceLocation& at = where(literal, rule.location);
    if (!literal.aggregate) throw RuleError("an aggregate condition without its aggregate", at);
    const Aggregate& a = *literal.aggregate;
    const char* op = aggregate_name(a.op);
    const bool by_witness = a.op == Aggregate::Op::kArgMin || a.op == Aggregate::Op::kArgMax;
    if (literal.variable.empty()) throw RuleError(std::string(op) + " needs a variable", at);
    if (a.body.empty()) throw RuleError(std::string(op) + " needs conditions", at);
    if (a.op != Aggregate::Op::kCount && !a.value) {
      throw RuleError(std::string(op) + " needs the value it ranges over", at);
    }
    if (by_witness && a.witness.empty()) {
      throw RuleError(std::string(op) + " needs the variable it chooses", at);
    }
    for (const Literal& b : a.body) {
      if (b.kind == Literal::Kind::kAggregate) {
        throw RuleError("an aggregate cannot contain another aggregate", where(b, at));
      }
    }
    // A solution is a combination of matching facts: a wildcard of a pattern tells two of them
    // apart too (`count(on(_, ?b))` counts the blocks on ?b), so it becomes a variable that
    // no rule can spell.
    std::vector<Literal> body = a.body;
    int wildcards = 0;
    for (Literal& b : body) {
      if (b.kind != Literal::Kind::kPositive) continue;
      for (PatternArg& arg : b.pattern.args) {
        if (arg.kind() == PatternArg::Kind::kWildcard) {
          arg = var(std::string(kAggregateWildcard) + std::to_string(++wildcards));
        }
      }
    }
    // Variables inside, and variables the rest of the rule uses.
    std::vector<std::string> inside;
    for (const Literal& b : body) add_unique(inside, literal_variables(b));
    if (a.value) add_unique(inside, expression_variables(*a.value));
    if (by_witness) add_unique(inside, {a.witness});
    std::set<std::string> outside;
    for (std::size_t j = 0; j < rule.body.size(); ++j) {
      if (j == i) continue;
      const Literal& other = rule.body[j];
      if (other.kind == Literal::Kind::kAggregate) {
        outside.insert(other.variable);
      } else {
        for (const std::string& v : literal_variables(other)) outside.insert(v);
      }
    }
    for (const PatternArg& h : rule.head.args) {
      if (h.kind() == PatternArg::Kind::kVariable) outside.insert(h.variable_name());
    }
    if (std::find(inside.begin(), inside.end(), literal.variable) != inside.end()) {
      throw RuleError(
          "the result " + var_text(literal.variable) + " of " + op + " is used inside it", at);
    }
    const std::set<std::string> binders = binding_variables(body);
    std::vector<std::string> group;
    std::vector<std::string> local;
    for (const std::string& v : inside) {
      const bool bound = binders.count(v) > 0;
      if (outside.count(v) > 0) {
        if (!bound) {
          throw RuleError(var_text(v) + " is used inside " + op +
                              " and outside it, so it names a group: a pattern or 'let' of the " +
                              op + " must give it its value",
                          at);
        }
        group.push_back(v);
      } else if (bound) {
        local.push_back(v);
      }
    }
    auto require_bound = [&](const std::string& v, const char* what) {
      if (binders.count(v) == 0) {
        throw RuleError(std::string("the ") + what + " of " + op + " uses " + var_text(v) +
                            ", which no pattern or 'let' inside it binds",
                        at);
      }
    };
    if (by_witness) require_bound(a.witness, "choice");
    if (a.value) {
      for (const std::string& v : expression_variables(*a.value)) require_bound(v, "value");
    }

    SplitAggregate split;
    split.literal = i;
    if (a.op == Aggregate::Op::kCount || a.op == Aggregate::Op::kSum) {
      std::vector<Literal> rest;
      for (std::size_t j = 0; j < rule.body.size(); ++j) {
        if (j != i && rule.body[j].kind != Literal::Kind::kAggregate) rest.push_back(rule.body[j]);
      }
      const std::set<std::string> bound_outside = binding_variables(rest);
      split.zero_when_empty = std::all_of(group.begin(), group.end(), [&](const std::string& g) {
        return bound_outside.count(g) > 0;
      });
    }
    AggregateState& state = split.state;
    state.source = literal.aggregate;
    state.text = literal_text(literal);
    state.group_arity = group.size();
    state.columns = group;
    state.columns.insert(state.columns.end(), local.begin(), local.end());
    Rule& contributors = split.contributors;
    contributors.body = body;
    if (a.value) {
      const Expr& v = *a.value;
      if (v.kind() == Expr::Kind::kVariable) {
        state.value_column =
            static_cast<int>(std::find(state.columns.begin(), state.columns.end(), v.name()) -
                             state.columns.begin());
      } else {
        contributors.body.push_back(Literal::assign(std::string(kAggregateValue), v));
        contributors.body.back().location = at;
        state.columns.emplace_back(kAggregateValue);
        state.value_column = static_cast<int>(state.columns.size()) - 1;
      }
    }
    if (by_witness) {
      state.witness_column = static_cast<int>(
          std::find(state.columns.begin(), state.columns.end(), a.witness) - state.columns.begin());
    }
    if (state.columns.size() > static_cast<std::size_t>(Engine::kMaxArity) ||
        group.size() + 1 > static_cast<std::size_t>(Engine::kMaxArity)) {
      throw RuleError(std::string(op) + " has more than " + std::to_string(Engine::kMaxArity) +
                          " variables (each '_' of its patterns counts: it tells solutions apart)",
                      at);
    }
    const std::string tag = rule.name + "#" + std::to_string(i);
    contributors.name = rule.name + "/" + op + "#" + std::to_string(i) + "/solutions";
    contributors.location = at;
    contributors.head.predicate = "__solutions:" + tag + "/" + std::to_string(state.columns.size());
    contributors.head.location = at;
    for (const std::string& c : state.columns) contributors.head.args.push_back(var(c));
    split.result.predicate =
        "__" + std::string(op) + ":" + tag + "/" + std::to_string(group.size() + 1);
    split.result.location = at;
    for (const std::string& g : group) split.result.args.push_back(var(g));
    split.result.args.push_back(var(literal.variable));
    split.name = rule.name + "/" + op + "#" + std::to_string(i);
    rule.body[i] = Literal::positive(split.result);
    rule.body[i].location = at;
    out.push_back(std::move(split));
  }
  return out;
}

std::vector<Rule> zero_rules(const Rule& main, const std::vector<SplitAggregate>& split) {
  std::vector<const SplitAggregate*> zeroable;
  for (const SplitAggregate& a : split) {
    if (a.zero_when_empty) zeroable.push_back(&a);
  }
  if (zeroable.size() > kMaxZeroAggregates) {
    throw RuleError("more than " + std::to_string(kMaxZeroAggregates) +
                        " counts or sums over groups the rule binds: each needs a rule for its "
                        "empty groups, and every combination of them one more",
                    main.location);
  }
  std::vector<Rule> out;
  for (std::size_t subset = 1; subset < (std::size_t{1} << zeroable.size()); ++subset) {
    Rule z = main;
    for (std::size_t k = 0; k < zeroable.size(); ++k) {
      if ((subset & (std::size_t{1} << k)) == 0) continue;
      const SplitAggregate& a = *zeroable[k];
      Pattern none;
      none.predicate = a.contributors.head.predicate;
      none.location = a.result.location;
      for (std::size_t c = 0; c < a.state.columns.size(); ++c) {
        none.args.push_back(c < a.state.group_arity ? var(a.state.columns[c]) : any());
      }
      const std::string& result = a.result.args.back().variable_name();
      z.body[a.literal] = Literal::negated(std::move(none));
      z.body[a.literal].location = a.result.location;
      z.body.push_back(Literal::assign(result, Expr(Constant(std::int64_t{0}))));
      z.body.back().location = a.result.location;
    }
    out.push_back(std::move(z));
  }
  return out;
}

void EngineImpl::relink_aggregates() {
  for (AggregateState& a : aggregates_) {
    pred(a.contributors).aggregate_of = -1;
    if (!rules_[a.rule.value()].alive) a.changed.clear();
  }
  for (std::size_t i = 0; i < aggregates_.size(); ++i) {
    const AggregateState& a = aggregates_[i];
    if (rules_[a.rule.value()].alive) pred(a.contributors).aggregate_of = static_cast<int>(i);
  }
}

void EngineImpl::refresh_aggregates(int stratum) {
  for (AggregateState& a : aggregates_) {
    if (!a.changed.empty() && pred(a.result).stratum == stratum) refresh_aggregate(a);
  }
}

namespace {

// The result of one group, or nothing (no solution, or a sum that is not a finite number).
struct Outcome {
  std::optional<Term> value;
  std::string problem;
};

Outcome compute(const AggregateState& a, const std::vector<std::span<const Term>>& solutions) {
  Outcome out;
  if (solutions.empty()) return out;
  const Aggregate::Op op = a.source->op;
  if (op == Aggregate::Op::kCount) {
    out.value = Term::integer(static_cast<std::int64_t>(solutions.size()));
    return out;
  }
  const auto value = [&](std::size_t i) {
    return solutions[i][static_cast<std::size_t>(a.value_column)];
  };
  if (op == Aggregate::Op::kSum) {
    // Integers are summed exactly (at most 65535 of them, each below 2^63 in size, fit in
    // 128 bits); the sum is an integer if every value is one and the total fits in 64 bits.
    __extension__ using Wide = __int128;
    Wide whole = 0;
    double real = 0;
    bool integral = true;
    for (std::size_t i = 0; i < solutions.size(); ++i) {
      const Term v = value(i);
      if (!v.is_number()) {
        out.problem = "sum over a value that is not a number";
        return out;
      }
      if (v.is_int()) {
        whole += v.as_int();
      } else {
        integral = false;
        real += v.as_float();
      }
    }
    const bool fits = whole >= std::numeric_limits<std::int64_t>::min() &&
                      whole <= std::numeric_limits<std::int64_t>::max();
    if (integral && fits) {
      out.value = Term::integer(static_cast<std::int64_t>(whole));
      return out;
    }
    const double total = static_cast<double>(whole) + real;
    if (std::isfinite(total)) {
      out.value = Term::real(total);
    } else {
      out.problem = "the sum is not a finite number";
    }
    return out;
  }
  // An order needs values of one kind: a symbol and a number have none.
  bool symbols = false;
  bool numbers = false;
  for (std::size_t i = 0; i < solutions.size(); ++i)
    (value(i).is_symbol() ? symbols : numbers) = true;
  if (symbols && numbers) {
    out.problem = std::string(aggregate_name(op)) +
                  " over symbols and numbers, which have no order between them";
    return out;
  }
  if (op == Aggregate::Op::kMin || op == Aggregate::Op::kMax) {
    // Solutions come sorted by value.
    out.value = value(op == Aggregate::Op::kMin ? 0 : solutions.size() - 1);
  } else {
    // argmin, argmax: sorted best first.
    out.value = solutions.front()[static_cast<std::size_t>(a.witness_column)];
  }
  return out;
}

}  // namespace

void EngineImpl::refresh_aggregate(AggregateState& a) {
  std::vector<FactId> changed;
  changed.swap(a.changed);
  const std::size_t g = a.group_arity;
  const std::uint64_t group_mask = g == 0 ? 0 : (~std::uint64_t{0} >> (64 - g));
  // The distinct groups that changed.
  std::vector<std::vector<Term>> groups;
  std::unordered_multimap<std::uint64_t, std::size_t> seen;
  for (FactId f : changed) {
    const std::span<const Term> key = args(f).first(g);
    const std::uint64_t h = index_key(key, group_mask);
    bool known = false;
    for (auto [it, end] = seen.equal_range(h); it != end && !known; ++it) {
      known = std::equal(key.begin(), key.end(), groups[it->second].begin());
    }
    if (known) continue;
    seen.emplace(h, groups.size());
    groups.emplace_back(key.begin(), key.end());
  }
  const Aggregate::Op op = a.source->op;
  const bool by_witness = op == Aggregate::Op::kArgMin || op == Aggregate::Op::kArgMax;
  const bool descending = op == Aggregate::Op::kArgMax;
  std::vector<FactId> solutions;
  std::vector<FactId> results;
  for (const std::vector<Term>& group : groups) {
    const std::uint64_t h = index_key(group, group_mask);
    const auto same_group = [&](FactId f) {
      const std::span<const Term> key = args(f).first(g);
      return node(f).label == Label::kIn && std::equal(key.begin(), key.end(), group.begin());
    };
    solutions.clear();
    const std::vector<FactId>* members =
        g == 0 ? &pred(a.contributors).in_facts : bucket(a.contributors, a.group_index, h);
    if (members != nullptr) {
      for (FactId f : *members) {
        if (same_group(f)) solutions.push_back(f);
      }
    }
    if (solutions.size() > std::numeric_limits<std::uint16_t>::max()) {
      throw ResourceLimitError("'" + a.text + "' has " + std::to_string(solutions.size()) +
                                   " solutions in one group; an aggregate's group may have at "
                                   "most 65535",
                               "aggregate group", std::numeric_limits<std::uint16_t>::max(),
                               rules_[rules_[a.rule.value()].parent.value()].source.name,
                               rules_[a.rule.value()].source.location);
    }
    // Best first (argmin/argmax), ascending value (min/max), or by the values themselves
    // (count/sum): a deterministic order for the in-list and for ties.
    const auto lexicographic = [&](std::span<const Term> x, std::span<const Term> y) {
      for (std::size_t c = 0; c < x.size(); ++c) {
        const int r = compare_exactly(x[c], y[c], symbols_);
        if (r != 0) return r;
      }
      return 0;
    };
    std::sort(solutions.begin(), solutions.end(), [&](FactId x, FactId y) {
      const std::span<const Term> ax = args(x);
      const std::span<const Term> ay = args(y);
      if (a.value_column >= 0) {
        const auto v = static_cast<std::size_t>(a.value_column);
        const int r = compare_terms(ax[v], ay[v], symbols_);
        if (r != 0) return descending ? r > 0 : r < 0;
      }
      if (by_witness) {
        const auto w = static_cast<std::size_t>(a.witness_column);
        const int r = compare_terms(ax[w], ay[w], symbols_);
        if (r != 0) return r < 0;
      }
      return lexicographic(ax, ay) < 0;
    });
    std::vector<std::span<const Term>> values;
    values.reserve(solutions.size());
    for (FactId f : solutions) values.push_back(args(f));
    Outcome outcome = compute(a, values);
    if (!outcome.problem.empty()) {
      const CompiledRule& parent = rules_[rules_[a.rule.value()].parent.value()];
      record_issue({parent.source.name, rules_[a.rule.value()].source.location,
                    "'" + a.text + "': " + outcome.problem});
    }
    // The justifications this aggregate now has for the group (on IN results only: one
    // whose result is OUT had an antecedent go OUT, and was deleted with it).
    std::vector<JustificationId> old;
    results.clear();
    const std::vector<FactId>* present =
        g == 0 ? &pred(a.result).in_facts : bucket(a.result, a.result_index, h);
    if (present != nullptr) {
      for (FactId f : *present) {
        if (same_group(f)) results.push_back(f);
      }
    }
    for (FactId f : results) {
      for (JustificationId j : node(f).justifications) {
        if (just(j).rule == a.rule) old.push_back(j);
      }
    }
    if (outcome.value && old.size() == 1) {
      // Unchanged (a contributor that went OUT and came back IN, say): keep it.
      const Justification& j = just(old.front());
      const std::span<const Term> result = args(j.head);
      const std::span<const FactId> in = in_list(j);
      if (result[g] == *outcome.value &&
          std::equal(in.begin(), in.end(), solutions.begin(), solutions.end())) {
        continue;
      }
    }
    if (outcome.value) {
      std::vector<Term> atom = group;
      atom.push_back(*outcome.value);
      const FactId head = find_or_create(a.result, atom);
      new_justification(a.rule, head, solutions, {}, {});
      if (node(head).label == Label::kOut) note_gain_candidate(head);
    }
    for (JustificationId j : old) {
      const FactId head = just(j).head;
      const bool was_support = node(head).support == j;
      delete_justification(j);
      if (was_support && node(head).label == Label::kIn) note_loss_candidate(head);
    }
  }
}

}  // namespace scenekb::engine::internal
