// why_not(): for every rule whose head unifies with an atom, where each candidate derivation
// stops.
#include <cmath>

#include "engine_impl.h"
#include "text.h"

namespace scenekb::engine {

using internal::ArgOp;
using internal::EngineImpl;
using internal::Label;
using internal::Step;

namespace {

class WhyNotSearch {
 public:
  WhyNotSearch(const EngineImpl& e, const internal::CompiledRule& rule, WhyNotRule& report,
               std::size_t limit, std::size_t budget)
      : e_(e), rule_(rule), report_(report), limit_(limit), budget_(budget) {}

  /// Searches the body from the bindings `unifies` left.
  void run() { search(0); }

  /// Binds the head's variables to the atom's arguments; false if the head does not unify.
  bool unifies(const Atom& atom) {
    values_.assign(rule_.slots.names.size(), Term());
    bound_.assign(rule_.slots.names.size(), 0);
    return match(atom.args, rule_.why_not_head);
  }

 private:
  bool match(std::span<const Term> args, const std::vector<ArgOp>& ops) {
    for (std::size_t i = 0; i < ops.size(); ++i) {
      const ArgOp& op = ops[i];
      switch (op.kind) {
        case ArgOp::Kind::kBind:
          values_[op.value] = args[i];
          bound_[op.value] = 1;
          break;
        case ArgOp::Kind::kCheckSlot:
          if (!(args[i] == values_[op.value])) return false;
          break;
        case ArgOp::Kind::kCheckConst:
          if (!(args[i] == rule_.constants[op.value])) return false;
          break;
        case ArgOp::Kind::kSkip:
          break;
      }
    }
    return true;
  }

  void fail(const Step& s, std::string reason) {
    if (report_.failures.size() >= limit_) {
      report_.truncated = true;
      return;
    }
    const Literal& l = rule_.source.body[s.literal];
    report_.failures.push_back({internal::bindings_text(rule_.slots, values_, bound_, e_.symbols_),
                                internal::literal_text(l),
                                l.location.known() ? l.location : l.pattern.location,
                                std::move(reason)});
  }

  // The candidate facts for a step, found as the engine's joins find them: one atom looked
  // up, an index bucket, or every IN fact of the predicate. Copied: the search may take long
  // and reads nothing else that could move them, but a copy costs little against a search.
  std::vector<FactId> candidates(const Step& s) const {
    if (s.index == Step::kProbeAtom) {
      std::vector<Term> atom;
      atom.reserve(s.args.size());
      for (const ArgOp& op : s.args) {
        atom.push_back(op.kind == ArgOp::Kind::kCheckConst ? rule_.constants[op.value]
                                                           : values_[op.value]);
      }
      auto f = e_.find(s.predicate, atom);
      if (!f) return {};
      return {*f};
    }
    std::uint64_t key = 0x51ED270B27A2C4D1ULL;  // as EngineImpl::index_key
    for (const ArgOp& op : s.key) {
      const Term v =
          op.kind == ArgOp::Kind::kCheckConst ? rule_.constants[op.value] : values_[op.value];
      key = internal::hash_combine(key, v.hash());
    }
    const std::vector<FactId>* bucket = e_.bucket(s.predicate, s.index, key);
    if (bucket == nullptr) return {};
    return *bucket;
  }

  // An aggregate's condition failed: say what its value is for the group, or that the group
  // has no solution. Its result facts carry the group's values, then the value.
  std::string aggregate_reason(const Step& s) const {
    std::string values;
    for (FactId f : e_.pred(s.predicate).in_facts) {
      const auto args = e_.args(f);
      bool same_group = true;
      for (std::size_t i = 0; i + 1 < s.args.size() && same_group; ++i) {
        const ArgOp& op = s.args[i];
        if (op.kind == ArgOp::Kind::kCheckConst) {
          same_group = args[i] == rule_.constants[op.value];
        } else if (op.kind != ArgOp::Kind::kSkip && bound_[op.value]) {
          same_group = args[i] == values_[op.value];
        }
      }
      if (!same_group) continue;
      if (!values.empty()) values += ", ";
      values += format_term(args[args.size() - 1], e_.symbols_);
    }
    return values.empty() ? "it has no solution here" : "its value here is " + values;
  }

  // False once the budget is spent: the search stops and says so.
  bool spend() {
    if (budget_ == 0) {
      report_.search_stopped = true;
      return false;
    }
    --budget_;
    return true;
  }

  void search(std::size_t k) {
    if (report_.search_stopped) return;
    if (k == rule_.why_not_plan.steps.size()) {
      report_.derivable = true;
      return;
    }
    const Step& s = rule_.why_not_plan.steps[k];
    const Literal& l = rule_.source.body[s.literal];
    switch (s.kind) {
      case Step::Kind::kScan: {
        bool any = false;
        const std::vector<Term> saved_values = values_;
        const std::vector<char> saved_bound = bound_;
        for (FactId f : candidates(s)) {
          if (e_.node(f).label != Label::kIn) continue;
          if (!spend()) return;
          if (!match(e_.args(f), s.args)) {
            values_ = saved_values;
            bound_ = saved_bound;
            continue;
          }
          any = true;
          search(k + 1);
          values_ = saved_values;
          bound_ = saved_bound;
        }
        if (!any) {
          fail(s,
               l.kind == Literal::Kind::kAggregate
                   ? aggregate_reason(s)
                   : "no fact matches " + internal::render_pattern(l.pattern, rule_.slots, values_,
                                                                   bound_, e_.symbols_));
        }
        return;
      }
      case Step::Kind::kTest: {
        Term v;
        std::string error;
        if (!s.program.evaluate(values_.data(), v, &error)) {
          fail(s, "error: " + error);
        } else if (!internal::is_true(v)) {
          fail(s, operand_values(s.literal) + " is false");
        } else {
          search(k + 1);
        }
        return;
      }
      case Step::Kind::kAssign: {
        std::string error;
        if (!s.program.evaluate(values_.data(), values_[s.slot], &error)) {
          fail(s, "error: " + error);
          return;
        }
        if (values_[s.slot].is_float() && !std::isfinite(values_[s.slot].as_float())) {
          fail(s, "error: the value is not a finite number");
          return;
        }
        bound_[s.slot] = 1;
        search(k + 1);
        bound_[s.slot] = 0;
        return;
      }
      case Step::Kind::kNegation: {
        const std::vector<Term> saved_values = values_;
        const std::vector<char> saved_bound = bound_;
        for (FactId f : candidates(s)) {
          if (!spend()) return;
          if (e_.node(f).label == Label::kIn && match(e_.args(f), s.args)) {
            values_ = saved_values;
            bound_ = saved_bound;
            fail(s, e_.format(s.predicate, e_.args(f)) + " holds");
            return;
          }
          values_ = saved_values;
          bound_ = saved_bound;
        }
        search(k + 1);
        return;
      }
    }
  }

  // The failed test with its operands' values, e.g. `0.5 < 0.05`.
  std::string operand_values(std::uint32_t literal) const {
    const Expr& test = rule_.source.body[literal].expr;
    for (const internal::TestTrace& t : rule_.tests) {
      if (t.literal != literal || t.operands.empty()) continue;
      std::vector<std::string> values;
      for (const internal::Program& p : t.operands) {
        Term v;
        std::string error;
        values.push_back(p.evaluate(values_.data(), v, &error) ? format_term(v, e_.symbols_)
                                                               : "error");
      }
      return internal::evaluated_text(test, values);
    }
    return test.to_string();
  }

  const EngineImpl& e_;
  const internal::CompiledRule& rule_;
  WhyNotRule& report_;
  std::size_t limit_;
  std::size_t budget_;
  std::vector<Term> values_;
  std::vector<char> bound_;
};

}  // namespace

WhyNot Engine::why_not(const Atom& atom) const {
  const EngineImpl& e = impl();
  e.check_atom(atom);
  WhyNot out;
  out.atom = format(atom);
  if (auto f = find(atom)) {
    out.holds = e.node(*f).label == Label::kIn;
    out.premise = e.node(*f).premise;
  }
  for (const internal::CompiledRule& rule : e.rules()) {
    if (!rule.alive || rule.head != atom.predicate) continue;
    WhyNotRule report;
    report.rule = rule.source.name;
    report.location = rule.source.location;
    WhyNotSearch search(e, rule, report, e.options_.why_not_limit, e.options_.why_not_budget);
    if (!search.unifies(atom)) continue;
    search.run();
    out.rules.push_back(std::move(report));
  }
  return out;
}

std::string WhyNot::to_string() const {
  std::string s = atom;
  s += holds ? (premise ? " holds (a premise)\n" : " holds\n") : " does not hold\n";
  if (rules.empty()) s += "  no rule concludes it\n";
  for (const WhyNotRule& r : rules) {
    s += "  rule " + r.rule;
    if (r.location.known()) s += " at " + r.location.to_string();
    s += r.derivable ? ": derivable now\n" : ":\n";
    for (const WhyNotCandidate& c : r.failures) {
      s += "    ";
      if (!c.bindings.empty()) {
        s += "with " + internal::bindings_joined(c.bindings) + ": ";
      }
      s += c.condition;
      if (c.location.known()) s += " (" + c.location.to_string() + ")";
      s += " fails: " + c.reason + "\n";
    }
    if (r.truncated) s += "    ... more candidates not shown\n";
    if (r.search_stopped) {
      s += "    ... search stopped: it examined as many candidate facts as it may "
           "(why_not_budget)\n";
    }
  }
  return s;
}

}  // namespace scenekb::engine
