// explain(): the justification tree of a fact, down to premises.
#include <algorithm>
#include <map>
#include <set>

#include "aggregates.h"
#include "engine_impl.h"
#include "literal_variables.h"
#include "store_inline.h"
#include "text.h"

namespace scenekb::engine {

using internal::EngineImpl;
using internal::Label;

namespace {

// Recursion is bounded by max_depth, which is at most kMaxExplainDepth.
constexpr std::size_t kMaxExplainDepth = 1000;

class Explainer {
 public:
  Explainer(const EngineImpl& e, std::size_t max_depth, std::size_t max_width,
            std::size_t max_lines)
      : e_(e), max_depth_(max_depth), max_width_(max_width), lines_left_(max_lines) {}

  ExplanationNode explain(FactId f, std::size_t depth = 0) {
    ExplanationNode out;
    out.fact = f;
    const internal::Node& n = e_.node(f);
    out.atom = display(f);
    if (n.label != Label::kIn) {
      out.kind = ExplanationNode::Kind::kNotHolding;
      return out;
    }
    if (!seen_.insert(f).second) {
      out.kind = ExplanationNode::Kind::kSeeAbove;
      return out;
    }
    if (n.support == internal::kPremiseSupport) {
      out.kind = ExplanationNode::Kind::kPremise;
      if (const Provenance* p = e_.provenance_of(f)) {
        out.source = p->source;
        out.time = p->time;
        if (p->update) {
          auto [it, fresh] = matches_.emplace(p->update.get(), matches_.size() + 1);
          out.update_match = it->second;
          out.update = internal::describe(*p->update, e_);
          if (fresh) {  // printed once, with what it saw
            spend(out.update->conditions.size() + (out.update->trigger_held.empty() ? 0 : 1));
          }
          out.source = out.update->heading();
          out.time = out.update->time;
        }
      }
      return out;
    }
    if (depth >= max_depth_ || lines_left_ == 0) {
      out.kind = ExplanationNode::Kind::kTruncated;
      seen_.erase(f);  // explained nowhere in this tree
      return out;
    }
    out.kind = ExplanationNode::Kind::kDerived;
    out.justification = n.support;
    for (JustificationId j : n.justifications) {
      if (j != n.support && e_.justification_valid(j)) ++out.other_valid_justifications;
    }
    const internal::Justification& j = e_.just(n.support);
    const internal::CompiledRule& rule = e_.rules()[j.rule.value()];
    out.rule = rule.source.name;
    out.rule_location = rule.source.location;
    if (rule.aggregate >= 0) {
      return aggregate(out, e_.aggregates_[static_cast<std::size_t>(rule.aggregate)], f, j, depth);
    }
    // Copies: recursion below reads other justifications.
    const auto values_view = e_.bindings(j);
    const std::vector<Term> values(values_view.begin(), values_view.end());
    std::vector<char> bound(values.size(), 1);
    out.bindings = internal::bindings_text(rule.slots, values, bound, e_.symbols_);
    for (const internal::TestTrace& t : rule.tests) out.tests.push_back(trace(rule, t, values));
    for (std::uint32_t literal : rule.negated_literal) {
      const Pattern& p = rule.source.body[literal].pattern;
      if (const internal::AggregateState* a = aggregate_of(p.predicate)) {
        // A count or sum of a group with no solution, which is 0.
        out.absent.push_back(internal::aggregate_text(*a->source) + " = 0: no solution");
        continue;
      }
      out.absent.push_back("not " +
                           internal::render_pattern(p, rule.slots, values, bound, e_.symbols_));
    }
    const auto in_view = e_.in_list(j);
    const std::vector<FactId> in(in_view.begin(), in_view.end());
    explain_children(out, in, depth);
    return out;
  }

 private:
  // Lines of the explanation's budget, which never goes below 0.
  void spend(std::size_t lines) { lines_left_ -= std::min(lines, lines_left_); }

  // At most max_width_ reasons of one step; the rest are counted. Every reason shown gets its
  // line before any is explained further, so the lines run out deep in the tree, not across.
  void explain_children(ExplanationNode& out, const std::vector<FactId>& in, std::size_t depth) {
    spend(out.tests.size() + out.absent.size() + std::min(in.size(), max_width_));
    for (FactId a : in) {
      if (out.children.size() == max_width_) {
        out.omitted_children = in.size() - max_width_;
        break;
      }
      out.children.push_back(explain(a, depth + 1));
    }
  }

  // A fact as the user knows it: the engine's own facts for an aggregate are shown as the
  // aggregate and its value, or as one solution of it.
  std::string display(FactId f) const {
    const internal::Node& n = e_.node(f);
    const internal::PredicateData& p = e_.pred(n.predicate);
    if (p.aggregate_of >= 0) {
      return solution_text(e_.aggregates_[static_cast<std::size_t>(p.aggregate_of)], f);
    }
    if (p.internal) {
      for (const internal::AggregateState& a : e_.aggregates_) {
        if (a.result != n.predicate) continue;
        return internal::aggregate_text(*a.source) + " = " +
               format_term(e_.args(f)[a.group_arity], e_.symbols_);
      }
    }
    return e_.format(n.predicate, e_.args(f));
  }

  // The aggregate whose contributors `predicate` holds, if any.
  const internal::AggregateState* aggregate_of(const std::string& predicate) const {
    for (const internal::AggregateState& a : e_.aggregates_) {
      if (e_.pred(a.contributors).name == predicate) return &a;
    }
    return nullptr;
  }

  // A contributor of an aggregate: the values of one solution of its conditions.
  std::string solution_text(const internal::AggregateState& a, FactId f) const {
    const auto values = e_.args(f);
    std::string s = "solution";
    for (std::size_t c = 0; c < a.columns.size() && c < values.size(); ++c) {
      const std::string& name = a.columns[c];
      if (name == internal::kAggregateValue) continue;  // the step's tests show it
      s += (c ? ", " : " ") + internal::binding_name(name) + "=" +
           format_term(values[c], e_.symbols_);
    }
    return s;
  }

  // An aggregate's result: the aggregate as written, its group and result, and every
  // solution it ranged over (for min, max, argmin and argmax, best first).
  ExplanationNode aggregate(ExplanationNode& out, const internal::AggregateState& a, FactId f,
                            const internal::Justification& j, std::size_t depth) {
    const auto values = e_.args(f);
    const internal::CompiledRule& parent = e_.rules()[e_.rules()[j.rule.value()].parent.value()];
    out.rule = parent.source.name;
    for (std::size_t g = 0; g < a.group_arity; ++g) {
      out.bindings.emplace_back(internal::var_text(a.columns[g]),
                                format_term(values[g], e_.symbols_));
    }
    const auto in_view = e_.in_list(j);
    const std::vector<FactId> in(in_view.begin(), in_view.end());
    out.aggregated = in.size();
    explain_children(out, in, depth);
    return out;
  }

  TestTrace trace(const internal::CompiledRule& rule, const internal::TestTrace& t,
                  const std::vector<Term>& values) const {
    TestTrace out;
    out.expression = internal::literal_text(rule.source.body[t.literal]);
    for (const internal::Program& p : t.operands) {
      Term v;
      std::string error;
      out.operands.push_back(p.evaluate(values.data(), v, &error) ? format_term(v, e_.symbols_)
                                                                  : "error: " + error);
    }
    out.evaluated = internal::evaluated_text(rule.source.body[t.literal].expr, out.operands);
    Term v;
    std::string error;
    if (t.whole.evaluate(values.data(), v, &error)) {
      out.result = internal::is_true(v) ? "true" : "false";
    } else {
      out.result = "error: " + error;
    }
    return out;
  }

  const EngineImpl& e_;
  std::size_t max_depth_;
  std::size_t max_width_;
  std::size_t lines_left_;
  std::set<FactId> seen_;
  std::map<const void*, std::size_t> matches_;  // update matches, numbered as met
};

// What has been printed already: an update match's record is printed once.
struct Printed {
  std::set<std::size_t> matches;
};

void print(const ExplanationNode& n, int depth, std::string& out, Printed& printed) {
  std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
  out += pad + n.atom;
  switch (n.kind) {
    case ExplanationNode::Kind::kNotHolding:
      out += "  [does not hold]\n";
      return;
    case ExplanationNode::Kind::kSeeAbove:
      out += "  [see above]\n";
      return;
    case ExplanationNode::Kind::kTruncated:
      out += "  [derived; not shown here: explain this fact, or allow more lines, to go on]\n";
      return;
    case ExplanationNode::Kind::kPremise:
      if (n.update && n.update_match != 0 && !printed.matches.insert(n.update_match).second) {
        // Another premise of a match shown above: said once.
        out += "  [premise from update " + n.update->update +
               (n.update->alternative > 0 ? ", else " + std::to_string(n.update->alternative)
                                          : std::string()) +
               ", the match shown above]\n";
        return;
      }
      out += "  [premise";
      if (!n.source.empty()) out += " from " + n.source;
      if (n.time && !n.update) out += " at t=" + format_term(Term::real(*n.time), SymbolTable{});
      out += "]";
      if (n.update) {
        // What the match added to the event (whose values the heading shows).
        std::vector<Binding> added;
        for (const Binding& b : n.update->bindings) {
          if (std::find(n.update->from_event.begin(), n.update->from_event.end(), b.first) ==
              n.update->from_event.end()) {
            added.push_back(b);
          }
        }
        if (!added.empty()) out.append(" with ").append(internal::bindings_joined(added));
        out += "\n";
        if (!n.update->trigger_held.empty()) {
          out.append(pad).append("  when ").append(n.update->trigger_held).append("\n");
        }
        for (const std::string& c : n.update->conditions) {
          out.append(pad).append("  saw ").append(c).append("\n");
        }
        return;
      }
      out += "\n";
      return;
    case ExplanationNode::Kind::kDerived:
      break;
  }
  out += "  [rule " + n.rule;
  if (n.rule_location.known()) out += " at " + n.rule_location.to_string();
  if (n.aggregated) {
    out +=
        ", over " + std::to_string(*n.aggregated) + " solution" + (*n.aggregated == 1 ? "" : "s");
  }
  out += "]";
  if (!n.bindings.empty()) out.append(" with ").append(internal::bindings_joined(n.bindings));
  if (n.other_valid_justifications > 0) {
    out += " (+" + std::to_string(n.other_valid_justifications) + " other valid derivation" +
           (n.other_valid_justifications > 1 ? "s" : "") + ")";
  }
  out += "\n";
  for (const TestTrace& t : n.tests) {
    out += pad + "  test " + t.expression;
    if (!t.operands.empty()) out += ": " + t.evaluated;
    out += " is " + t.result + "\n";
  }
  for (const std::string& a : n.absent)
    out.append(pad).append("  ").append(a).append("  [absent]\n");
  for (const ExplanationNode& c : n.children) print(c, depth + 1, out, printed);
  if (n.omitted_children > 0) {
    out += pad + "  ... " + std::to_string(n.omitted_children) + " more reason" +
           (n.omitted_children == 1 ? "" : "s") + " not shown (a larger width shows them)\n";
  }
}

}  // namespace

std::string Explanation::to_string() const {
  std::string out;
  Printed printed;
  print(root, 0, out, printed);
  return out;
}

Explanation Engine::explain(FactId fact) const {
  return explain(fact, impl().options_.explain_depth);
}

Explanation Engine::explain(FactId fact, std::size_t max_depth) const {
  const EngineImpl& e = impl();
  if (!fact.valid() || fact.value() >= e.nodes_size() || !e.node(fact).alive) {
    throw InvalidIdError("fact id " + std::to_string(fact.value()) + " is not live");
  }
  return {Explainer(e, std::min(max_depth, kMaxExplainDepth), e.options_.explain_width,
                    e.options_.explain_lines)
              .explain(fact)};
}

}  // namespace scenekb::engine
