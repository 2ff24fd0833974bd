// Property test: over seeded random rule sets (recursion, negation, wildcards, tests) and
// random sequences of asserts, retracts and batches, after every operation
//  - the IN set equals a from-scratch stratified fixpoint computed by a separate, naive
//    evaluator written here;
//  - every IN fact that is not a premise has a valid justification;
//  - the change set is exactly the difference between the IN sets before and after.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "scenekb/engine/engine.h"

namespace scenekb::engine {
namespace {

constexpr int kDomain = 4;     // terms are the integers 0..3
constexpr int kVariables = 4;  // V0..V3

struct PredSpec {
  std::string name;
  int arity;
  int level;  // -1: premise
};

struct ArgSpec {
  enum Kind { kVar, kConst, kWild } kind;
  int value;
};

struct LitSpec {
  int pred;
  std::vector<ArgSpec> args;
};

struct TestSpec {
  bool less;  // else not-equal
  int a, b;   // variables
};

struct RuleSpec {
  int head;
  std::vector<ArgSpec> head_args;
  std::vector<LitSpec> positive;
  std::vector<LitSpec> negated;
  std::vector<TestSpec> tests;
};

// A fact as one integer: predicate, then up to two arguments in base kDomain.
int encode(int pred, int a, int b) { return (pred * kDomain + a) * kDomain + b; }

class Universe {
 public:
  explicit Universe(std::mt19937_64& rng) : rng_(rng) {
    preds_ = {{"e0", 2, -1}, {"e1", 1, -1}, {"e2", 2, -1}};
    for (int i = 0; i < 6; ++i) {
      preds_.push_back({"d" + std::to_string(i), 1 + static_cast<int>(pick(2)), i / 2});
    }
    for (int d = 3; d < static_cast<int>(preds_.size()); ++d) {
      int rules = 1 + static_cast<int>(pick(2));
      for (int r = 0; r < rules; ++r) rules_.push_back(random_rule(d));
    }
  }

  const std::vector<PredSpec>& preds() const { return preds_; }
  const std::vector<RuleSpec>& rules() const { return rules_; }

  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

  // The model: for each level, rules of that level to a naive fixpoint.
  std::vector<char> fixpoint(const std::set<int>& premises) const {
    std::vector<char> model(static_cast<std::size_t>(encode(static_cast<int>(preds_.size()), 0, 0)),
                            0);
    for (int f : premises) model[static_cast<std::size_t>(f)] = 1;
    for (int level = 0; level < 3; ++level) {
      bool changed = true;
      while (changed) {
        changed = false;
        for (const RuleSpec& r : rules_) {
          if (preds_[static_cast<std::size_t>(r.head)].level != level) continue;
          int values[kVariables] = {};
          changed = enumerate(r, 0, values, model) || changed;
        }
      }
    }
    return model;
  }

  Rule to_rule(const RuleSpec& spec, int index) const {
    RuleBuilder b("r" + std::to_string(index));
    for (const LitSpec& l : spec.positive)
      b.when(preds_[static_cast<std::size_t>(l.pred)].name, args(l.args));
    for (const LitSpec& l : spec.negated)
      b.unless(preds_[static_cast<std::size_t>(l.pred)].name, args(l.args));
    for (const TestSpec& t : spec.tests) {
      Expr a = ev("V" + std::to_string(t.a));
      Expr c = ev("V" + std::to_string(t.b));
      b.test(t.less ? a < c : not_equal(a, c));
    }
    return b.then(preds_[static_cast<std::size_t>(spec.head)].name, args(spec.head_args));
  }

  int random_premise_fact() {
    int p = static_cast<int>(pick(3));
    return encode(
        p, static_cast<int>(pick(kDomain)),
        preds_[static_cast<std::size_t>(p)].arity == 2 ? static_cast<int>(pick(kDomain)) : 0);
  }

  Atom to_atom(Engine& engine, int fact) const {
    int b = fact % kDomain;
    int a = (fact / kDomain) % kDomain;
    const PredSpec& p = preds_[static_cast<std::size_t>(fact / (kDomain * kDomain))];
    Atom atom{engine.predicate(p.name, p.arity), {Term::integer(a)}};
    if (p.arity == 2) atom.args.push_back(Term::integer(b));
    return atom;
  }

  // The engine's IN set in the same encoding.
  std::set<int> in_set(const Engine& engine) const {
    std::set<int> out;
    for (FactId f : engine.facts()) {
      AtomView atom = engine.atom(f);
      const std::string& name = engine.predicate_name(atom.predicate);
      if (name.starts_with("__")) continue;
      auto it = std::find_if(preds_.begin(), preds_.end(),
                             [&](const PredSpec& p) { return p.name == name; });
      int pred = static_cast<int>(it - preds_.begin());
      out.insert(encode(pred, static_cast<int>(atom.args[0].as_int()),
                        atom.args.size() > 1 ? static_cast<int>(atom.args[1].as_int()) : 0));
    }
    return out;
  }

  std::string text(int fact) const {
    int b = fact % kDomain;
    int a = (fact / kDomain) % kDomain;
    const PredSpec& p = preds_[static_cast<std::size_t>(fact / (kDomain * kDomain))];
    return p.name + "(" + std::to_string(a) + (p.arity == 2 ? ", " + std::to_string(b) : "") + ")";
  }

 private:
  std::vector<PatternArg> args(const std::vector<ArgSpec>& specs) const {
    std::vector<PatternArg> out;
    for (const ArgSpec& a : specs) {
      if (a.kind == ArgSpec::kVar) out.push_back(var("V" + std::to_string(a.value)));
      if (a.kind == ArgSpec::kConst) out.emplace_back(a.value);
      if (a.kind == ArgSpec::kWild) out.push_back(any());
    }
    return out;
  }

  RuleSpec random_rule(int head) {
    RuleSpec r;
    r.head = head;
    const int level = preds_[static_cast<std::size_t>(head)].level;
    std::vector<int> positive_ok;
    std::vector<int> negative_ok;
    for (int p = 0; p < static_cast<int>(preds_.size()); ++p) {
      int l = preds_[static_cast<std::size_t>(p)].level;
      if (l <= level) positive_ok.push_back(p);  // recursion within a level is allowed
      if (l < level) negative_ok.push_back(p);   // negation only of lower levels
    }
    const std::vector<int>& grounded = negative_ok;
    std::set<int> bound;
    const std::size_t positives = 1 + pick(3);
    for (std::size_t i = 0; i < positives; ++i) {
      // The first condition reads a premise or a lower level, so that the rule can fire
      // without waiting on its own level; later ones may recurse.
      const std::vector<int>& from = i == 0 ? grounded : positive_ok;
      LitSpec l{from[pick(from.size())], {}};
      for (int k = 0; k < preds_[static_cast<std::size_t>(l.pred)].arity; ++k) {
        if (chance(0.1)) {
          l.args.push_back({ArgSpec::kConst, static_cast<int>(pick(kDomain))});
        } else {
          int v = static_cast<int>(pick(kVariables));
          l.args.push_back({ArgSpec::kVar, v});
          bound.insert(v);
        }
      }
      r.positive.push_back(l);
    }
    if (bound.empty()) {  // make sure the head has a variable to use
      r.positive[0].args[0] = {ArgSpec::kVar, 0};
      bound.insert(0);
    }
    std::vector<int> vars(bound.begin(), bound.end());
    for (int k = 0; k < preds_[static_cast<std::size_t>(head)].arity; ++k) {
      r.head_args.push_back({ArgSpec::kVar, vars[pick(vars.size())]});
    }
    if (chance(0.5)) {
      LitSpec l{negative_ok[pick(negative_ok.size())], {}};
      for (int k = 0; k < preds_[static_cast<std::size_t>(l.pred)].arity; ++k) {
        if (chance(0.25)) {
          l.args.push_back({ArgSpec::kWild, 0});
        } else if (chance(0.1)) {
          l.args.push_back({ArgSpec::kConst, static_cast<int>(pick(kDomain))});
        } else {
          l.args.push_back({ArgSpec::kVar, vars[pick(vars.size())]});
        }
      }
      r.negated.push_back(l);
    }
    if (chance(0.3) && vars.size() >= 2) {
      r.tests.push_back({chance(0.5), vars[0], vars[1]});
    }
    return r;
  }

  static int arg_value(const ArgSpec& a, const int* values) {
    return a.kind == ArgSpec::kVar ? values[a.value] : a.value;
  }

  bool holds(const LitSpec& l, const int* values, const std::vector<char>& model) const {
    const int arity = preds_[static_cast<std::size_t>(l.pred)].arity;
    // Wildcards: any value.
    for (int a = 0; a < kDomain; ++a) {
      for (int b = 0; b < (arity == 2 ? kDomain : 1); ++b) {
        int got[2] = {a, b};
        bool match = true;
        for (int k = 0; k < arity && k < 2 && match; ++k) {
          const ArgSpec& s = l.args[static_cast<std::size_t>(k)];
          if (s.kind != ArgSpec::kWild) match = got[k] == arg_value(s, values);
        }
        if (match && model[static_cast<std::size_t>(encode(l.pred, a, b))]) return true;
      }
    }
    return false;
  }

  // Tries every assignment of the variables; returns true if something new was derived.
  bool enumerate(const RuleSpec& r, int k, int* values, std::vector<char>& model) const {
    if (k < kVariables) {
      bool changed = false;
      for (int v = 0; v < kDomain; ++v) {
        values[k] = v;
        changed = enumerate(r, k + 1, values, model) || changed;
      }
      return changed;
    }
    for (const LitSpec& l : r.positive) {
      if (!holds(l, values, model)) return false;
    }
    for (const LitSpec& l : r.negated) {
      if (holds(l, values, model)) return false;
    }
    for (const TestSpec& t : r.tests) {
      bool ok = t.less ? values[t.a] < values[t.b] : values[t.a] != values[t.b];
      if (!ok) return false;
    }
    int a = arg_value(r.head_args[0], values);
    int b = r.head_args.size() > 1 ? arg_value(r.head_args[1], values) : 0;
    char& slot = model[static_cast<std::size_t>(encode(r.head, a, b))];
    if (slot) return false;
    slot = 1;
    return true;
  }

  std::mt19937_64& rng_;
  std::vector<PredSpec> preds_;
  std::vector<RuleSpec> rules_;
};

std::set<int> as_set(const std::vector<char>& model) {
  std::set<int> out;
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (model[i]) out.insert(static_cast<int>(i));
  }
  return out;
}

// Parameters: the seed, and whether joins use ordered-index ranges for every bounded scan
// (range_scan_min_facts = 0) and are planned again each time a predicate doubles or halves
// (replan_min_facts = 0), or, as by default, only for large predicates (never, here).
class RandomOperations : public ::testing::TestWithParam<std::tuple<int, bool>> {
 protected:
  static EngineOptions options() {
    EngineOptions o;
    if (std::get<1>(GetParam())) {
      o.range_scan_min_facts = 0;
      o.replan_min_facts = 0;
    }
    return o;
  }
  static int seed() { return std::get<0>(GetParam()); }
};

TEST_P(RandomOperations, InSetEqualsTheFixpointAfterEveryOperation) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed()));
  Universe u(rng);
  Engine engine(options());
  for (std::size_t i = 0; i < u.rules().size(); ++i) {
    engine.add_rule(u.to_rule(u.rules()[i], static_cast<int>(i)));
  }
  std::set<int> premises;
  std::set<int> before = u.in_set(engine);
  ASSERT_EQ(before, as_set(u.fixpoint(premises)));
  constexpr int kOperations = 250;
  std::size_t derived_changes = 0;  // guards against a vacuous run: derivations must happen
  std::size_t derived_outs = 0;
  for (int op = 0; op < kOperations; ++op) {
    Batch batch;
    std::string description;
    const std::size_t size = u.chance(0.2) ? 2 + u.pick(4) : 1;
    for (std::size_t i = 0; i < size; ++i) {
      int fact = u.random_premise_fact();
      // Retract more often when many premises are present, so the set stays mid-sized.
      bool retract = premises.count(fact) ? u.chance(0.7) : u.chance(0.1);
      if (retract) {
        batch.retract_fact(u.to_atom(engine, fact));
        premises.erase(fact);
        description += " -" + u.text(fact);
      } else {
        batch.assert_fact(u.to_atom(engine, fact));
        premises.insert(fact);
        description += " +" + u.text(fact);
      }
    }
    ChangeSet cs = engine.apply(batch);
    const std::set<int> after = u.in_set(engine);
    const std::set<int> expected = as_set(u.fixpoint(premises));
    ASSERT_EQ(after, expected) << "seed " << seed() << " operation " << op << ":" << description;

    std::set<std::string> reported;
    for (Change c : cs) {
      std::string text = engine.format(c.atom);
      if (text.starts_with("__")) continue;
      reported.insert((c.in ? "+" : "-") + text);
      if (text.starts_with("d")) {
        ++derived_changes;
        derived_outs += c.in ? 0 : 1;
      }
    }
    std::set<std::string> diff;
    for (int f : after) {
      if (!before.count(f)) diff.insert("+" + u.text(f));
    }
    for (int f : before) {
      if (!after.count(f)) diff.insert("-" + u.text(f));
    }
    ASSERT_EQ(reported, diff) << "seed " << seed() << " operation " << op << ":" << description;

    for (FactId f : engine.facts()) {
      if (engine.is_premise(f)) continue;
      bool valid = false;
      for (JustificationId j : engine.justifications(f))
        valid = valid || engine.justification(j).valid;
      ASSERT_TRUE(valid) << engine.format(engine.atom(f)) << " has no valid justification";
    }
    before = after;
  }
  EXPECT_GT(derived_changes, 20U) << "seed " << seed() << " derived almost nothing";
  EXPECT_GT(derived_outs, 5U) << "seed " << seed() << " never retracted a derivation";
  std::uint64_t replans = 0;
  for (RuleId id : engine.rules()) replans += engine.stats(id).plans - 1;
  if (std::get<1>(GetParam())) {
    EXPECT_GT(replans, 0U) << "seed " << seed() << " never replanned";
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomOperations,
                         ::testing::Combine(::testing::Range(1, 21), ::testing::Bool()));

// Retracting every premise, in any order, leaves nothing IN, and re-asserting them restores
// every label.
TEST(RandomOperationsRoundTrip, RetractAllThenReassertRestoresEveryLabel) {
  for (int seed = 100; seed < 110; ++seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    Universe u(rng);
    Engine engine;
    for (std::size_t i = 0; i < u.rules().size(); ++i)
      engine.add_rule(u.to_rule(u.rules()[i], static_cast<int>(i)));
    std::vector<int> premises(12);
    for (int& f : premises) f = u.random_premise_fact();
    for (int f : premises) engine.assert_fact(u.to_atom(engine, f));
    const std::set<int> full = u.in_set(engine);
    std::shuffle(premises.begin(), premises.end(), rng);
    for (int f : premises) engine.retract_fact(u.to_atom(engine, f));
    EXPECT_EQ(u.in_set(engine), as_set(u.fixpoint({}))) << "seed " << seed;
    for (int f : premises) engine.assert_fact(u.to_atom(engine, f));
    EXPECT_EQ(u.in_set(engine), full) << "seed " << seed;
  }
}

}  // namespace
}  // namespace scenekb::engine
