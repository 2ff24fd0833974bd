// Property test: random operations over a program that mixes every feature (functional
// premises of several arities and key sizes in one batch, negation, recursion, band tests, a
// user built-in that fails with std and non-std exceptions, events firing several updates,
// an update triggered by a derived fact going out, rules added and removed in batches, join
// plans made again as the KB grows and shrinks, band and grid scans), with an
// allocation failure injected at a random point of a random half of the operations. After every
// operation:
//  - if it threw, the engine is exactly as before it: the same premises with the same
//    provenance and the same IN facts;
//  - if it succeeded, its premises equal an independent model of batch semantics (for
//    batches), and its premises and IN facts equal those of a fresh engine built from
//    scratch with the same rules and premises (for every operation);
//  - the engine keeps working either way.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <new>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "scenekb/engine/engine.h"

// --- Allocation failure injection -------------------------------------------------------------
// Every operator new of this test executable counts down `fail_in`; the allocation that finds
// it at 0 throws std::bad_alloc. -1 never fails. Only the operation under test runs armed.
namespace {
long fail_in = -1;
bool injected = false;
std::size_t allocations = 0;  // by armed operations, to aim the next injection

void* allocate(std::size_t n) {
  ++allocations;
  if (fail_in >= 0) {
    const bool now = fail_in == 0;
    --fail_in;
    if (now) {
      injected = true;
      throw std::bad_alloc();
    }
  }
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace scenekb::engine {
namespace {

struct NotAStdException {};

// flaky(v): fails for some values, as a user's function might, with a BuiltinError, another
// std::exception, or something that is not a std::exception at all. Pure: the same value
// always gives the same outcome, so a fresh engine sees the same failures.
Term flaky(std::span<const Term> args) {
  const std::int64_t v = args[0].is_int() ? args[0].as_int() : 0;
  if (v == 3) throw NotAStdException{};
  if (v == 2) throw std::runtime_error("two is not welcome");
  if (v == 5) throw BuiltinError("five neither");
  return Term::integer(v % 2);
}

// Premise predicates: name, arity, functional key (-1: none).
struct PremiseSpec {
  const char* name;
  int arity;
  int key;
};
constexpr PremiseSpec kPremises[] = {
    {"pose", 2, 1},  // pose(o, x): one position per object
    {"conf", 2, 1},  // conf(o, c)
    {"cell", 3, 2},  // cell(o, i, v): one value per (o, i)
    {"mode", 1, 0},  // mode(m): one mode at all
    {"rel", 2, -1},  // rel(a, b): a relation
};

std::vector<Rule> rule_pool() {
  std::vector<Rule> r;
  r.push_back(RuleBuilder("high")
                  .when("pose", {var("O"), var("X")})
                  .test(ev("X") > 1)
                  .then("high", {var("O")}));
  r.push_back(RuleBuilder("pair")
                  .when("pose", {var("A"), var("X")})
                  .when("pose", {var("B"), var("Y")})
                  .test(not_equal(ev("A"), ev("B")))
                  .test(Expr::call("abs", {ev("X") - ev("Y")}) < 1.5)
                  .then("pair", {var("A"), var("B")}));
  r.push_back(RuleBuilder("close")  // two bands: a grid scan
                  .when("cell", {var("A"), var("I"), var("V")})
                  .when("cell", {var("B"), var("J"), var("W")})
                  .test(not_equal(ev("A"), ev("B")))
                  .test(Expr::call("abs", {ev("I") - ev("J")}) < 1.5)
                  .test(Expr::call("abs", {ev("V") - ev("W")}) < 1.5)
                  .then("close", {var("A"), var("B")}));
  r.push_back(RuleBuilder("trusted")
                  .when("conf", {var("O"), var("C")})
                  .test(ev("C") >= 2)
                  .unless("rel", {var("O"), any()})
                  .then("trusted", {var("O")}));
  r.push_back(RuleBuilder("linked_base")
                  .when("rel", {var("A"), var("B")})
                  .then("linked", {var("A"), var("B")}));
  r.push_back(RuleBuilder("linked_step")
                  .when("linked", {var("A"), var("B")})
                  .when("rel", {var("B"), var("C")})
                  .then("linked", {var("A"), var("C")}));
  r.push_back(RuleBuilder("odd")
                  .when("cell", {var("O"), var("I"), var("V")})
                  .test(equal(Expr::call("flaky", {ev("V")}), 1))
                  .then("odd", {var("O"), var("I")}));
  r.push_back(RuleBuilder("lonely")
                  .when("pose", {var("O"), any()})
                  .unless("linked", {var("O"), any()})
                  .then("lonely", {var("O")}));
  r.push_back(RuleBuilder("moded")
                  .when("mode", {var("M")})
                  .when("pose", {var("O"), var("X")})
                  .test(equal(ev("X"), ev("M")))
                  .then("moded", {var("O")}));
  r.push_back(RuleBuilder("calm")
                  .when("high", {var("O")})
                  .unless("trusted", {var("O")})
                  .then("calm", {var("O")}));
  // Aggregates: their results are recomputed, not matched, and must survive a rebuild.
  Aggregate nearest;
  nearest.op = Aggregate::Op::kArgMin;
  nearest.body = {Literal::positive({"pose", {var("P"), var("X")}, {}}),
                  Literal::positive({"rel", {var("O"), var("P")}, {}})};
  nearest.value = ev("X");
  nearest.witness = "P";
  r.push_back(
      RuleBuilder("lowest_partner").aggregate("L", nearest).then("lowest", {var("O"), var("L")}));
  Aggregate links;
  links.op = Aggregate::Op::kCount;
  links.body = {Literal::positive({"linked", {var("A"), var("B")}, {}})};
  r.push_back(RuleBuilder("fan_out").aggregate("N", links).then("fan_out", {var("A"), var("N")}));
  return r;
}

std::vector<UpdateRule> updates() {
  std::vector<UpdateRule> u;
  // Two updates on `seen`: both see the state before the event.
  u.push_back(UpdateRuleBuilder("seen_raises")
                  .on("seen", {var("O")})
                  .when("conf", {var("O"), var("C")})
                  .test(ev("C") < 3)
                  .assert_fact("conf", {ev("O"), ev("C") + 1})
                  .build());
  u.push_back(UpdateRuleBuilder("seen_places")
                  .on("seen", {var("O")})
                  .unless("pose", {var("O"), any()})
                  .assert_fact("pose", {ev("O"), Expr(0)})
                  .assert_fact("conf", {ev("O"), Expr(1)})
                  .build());
  u.push_back(UpdateRuleBuilder("moved")
                  .on("move", {var("O"), var("X")})
                  .assert_fact("pose", {ev("O"), ev("X")})
                  .retract_fact("rel", {ev("O"), std::nullopt})
                  .build());
  // Triggered by a change: a derived fact or a premise going OUT leaves a stamp (a rebuild
  // from premises sees facts only go IN, so it stamps nothing: the fresh engine agrees).
  u.push_back(UpdateRuleBuilder("unlonely_stamps")
                  .on_out("lonely", {var("O")})
                  .assert_fact("stamp", {ev("O")})
                  .build());
  u.push_back(UpdateRuleBuilder("unplaced_stamps")
                  .on_out("pose", {var("O"), any()})
                  .assert_fact("stamp", {ev("O")})
                  .build());
  u.push_back(UpdateRuleBuilder("reset")
                  .on("reset", {})
                  .retract_fact("pose", {std::nullopt, std::nullopt})
                  .retract_fact("mode", {std::nullopt})
                  .build());
  return u;
}

// What the comparisons look at: IN facts as text, and premises as text with provenance.
struct State {
  std::set<std::string> in;
  std::map<std::string, std::string> premises;
  friend bool operator==(const State&, const State&) = default;
  // So that a failed comparison shows the facts, not bytes.
  friend void PrintTo(const State& s, std::ostream* os) {
    *os << "IN:";
    for (const std::string& f : s.in) *os << " " << f;
    *os << "\n  premises:";
    for (const auto& [f, p] : s.premises) *os << " " << f << "[" << p << "]";
  }
};

std::string provenance_text(const Engine& e, FactId f) {
  const ExplanationNode n = e.explain(f).root;
  return n.source + "@" + (n.time ? std::to_string(*n.time) : "-");
}

State state_of(const Engine& e) {
  State s;
  for (FactId f : e.facts()) {
    const std::string text = e.format(e.atom(f));
    s.in.insert(text);
    if (e.is_premise(f)) s.premises[text] = provenance_text(e, f);
  }
  return s;
}

class Scenario {
 public:
  explicit Scenario(std::uint64_t seed)
      : rng_(seed), pool_(rule_pool()), updates_(updates()), engine_(replanning_often()) {
    setup(engine_);
  }

  // Join plans are made again from the first fact on, so allocation failures also hit
  // replanning, and the fresh engine (default options, other plans, full scans of small
  // predicates) checks that plans and indexes change only the order of matching.
  static EngineOptions replanning_often() {
    EngineOptions o;
    o.replan_min_facts = 0;
    o.range_scan_min_facts = 0;  // and every bounded scan walks a band or a grid
    return o;
  }

  std::uint64_t replans() const {
    std::uint64_t n = 0;
    for (RuleId id : engine_.rules()) n += engine_.stats(id).plans - 1;
    return n;
  }

  void setup(Engine& e) const {
    e.builtins().add("flaky", 1, flaky);
    for (const PremiseSpec& p : kPremises) {
      if (p.key >= 0) {
        e.declare_functional(p.name, p.arity, p.key);
      } else {
        e.predicate(p.name, p.arity);
      }
    }
    e.predicate("seen", 1);
    e.predicate("move", 2);
    e.predicate("reset", 0);
    e.predicate("stamp", 1);
    for (const UpdateRule& u : updates_) e.add_update_rule(u);
  }

  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }

  Atom random_premise(Engine& e) {
    const PremiseSpec& p = kPremises[pick(std::size(kPremises))];
    std::string text = std::string(p.name) + "(";
    for (int i = 0; i < p.arity; ++i) {
      const bool object = i == 0 || std::string(p.name) == "rel";
      text += (i ? ", " : "") + (object ? "o" + std::to_string(pick(4)) : std::to_string(pick(4)));
    }
    return e.parse_atom(text + ")");
  }

  // The model of a batch's effect on the premises: in order, an assert replaces the premise of
  // the same predicate and key (also one asserted earlier in the batch), a retract removes.
  void model_batch(const Batch& batch) {
    for (const Batch::Op& op : batch.ops()) {
      const std::string text = engine_.format(op.atom);
      if (!op.assert_it) {
        model_.erase(text);
        continue;
      }
      const std::string name = engine_.predicate_name(op.atom.predicate);
      int key = -1;
      for (const PremiseSpec& p : kPremises) {
        if (name == p.name) key = p.key;
      }
      if (key >= 0) {
        std::erase_if(model_, [&](const auto& entry) {
          const Atom other = engine_.parse_atom(entry.first);
          return other.predicate == op.atom.predicate &&
                 std::equal(other.args.begin(), other.args.begin() + key, op.atom.args.begin());
        });
      }
      model_[text] = op.provenance.source + "@" +
                     (op.provenance.time ? std::to_string(*op.provenance.time) : "-");
    }
  }

  // A fresh engine with the same rules and the premises `premises` (with their provenance).
  State from_scratch(const std::map<std::string, std::string>& premises) {
    Engine fresh;
    setup(fresh);
    std::vector<Rule> rules;
    for (RuleId id : engine_.rules()) rules.push_back(engine_.rule(id));
    fresh.add_rules(rules);
    Batch batch;
    for (const auto& [text, provenance] : premises) {
      const std::size_t at = provenance.rfind('@');
      Provenance p{provenance.substr(0, at), std::nullopt};
      if (provenance.substr(at + 1) != "-") p.time = std::stod(provenance.substr(at + 1));
      batch.assert_fact(fresh.parse_atom(text), p);
    }
    fresh.apply(batch);
    return state_of(fresh);
  }

  // One random operation; returns false if it threw.
  void step(bool inject) {
    const State before = state_of(engine_);
    const std::size_t kind = pick(10);
    Batch batch;
    Atom event;
    std::vector<Rule> to_add;
    std::optional<RuleId> to_remove;
    if (kind < 5) {
      const std::size_t n = 1 + pick(kind == 0 ? 40 : 6);
      for (std::size_t i = 0; i < n; ++i) {
        Atom a = random_premise(engine_);
        if (pick(4) == 0) {
          batch.retract_fact(std::move(a));
        } else {
          Provenance p{"src" + std::to_string(pick(3)), std::nullopt};
          if (pick(2) == 0) p.time = static_cast<double>(pick(100));
          batch.assert_fact(std::move(a), p);
        }
      }
    } else if (kind < 8) {
      const std::size_t which = pick(3);
      const std::string o = "o" + std::to_string(pick(4));
      event = engine_.parse_atom(which == 0   ? "seen(" + o + ")"
                                 : which == 1 ? "move(" + o + ", " + std::to_string(pick(4)) + ")"
                                              : "reset");
    } else if (kind == 8) {
      for (const Rule& r : pool_) {
        if (!engine_.find_rule(r.name) && pick(3) == 0) to_add.push_back(r);
      }
      if (to_add.empty()) return;
    } else {
      const std::vector<RuleId> present = engine_.rules();
      if (present.empty()) return;
      to_remove = present[pick(present.size())];
      // A rule others depend on may go: what it alone supported goes with it.
    }

    // Aim at a random allocation of the operation: up to as many as the last operation of
    // this kind made (measured), so that failures land anywhere in it, not only at its start.
    std::size_t& typical = typical_allocations_[kind < 5 ? 0 : kind < 8 ? 1 : kind - 6];
    if (inject) {
      fail_in = static_cast<long>(pick(std::max<std::size_t>(typical, 4)));
      injected = false;
    }
    allocations = 0;
    bool threw = false;
    ChangeSet applied;
    try {
      if (kind < 5) {
        applied = engine_.apply(batch);
      } else if (kind < 8) {
        engine_.fire(event, {"event", 1.5});
      } else if (kind == 8) {
        engine_.add_rules(to_add);
      } else {
        engine_.remove_rule(*to_remove);
      }
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    fail_in = -1;
    if (!threw) typical = std::max(typical, allocations);
    // A failure may be absorbed (a released arena run that cannot be recorded is leaked);
    // the operation then succeeded and is checked as such.
    ASSERT_TRUE(!threw || injected);
    ++(threw ? failed_ : succeeded_);
    const State after = state_of(engine_);
    if (threw) {
      ASSERT_EQ(after, before) << "a failed operation changed the engine";
      return;
    }
    if (kind < 5) {
      model_batch(batch);
      // ... and then a stamp for each `lonely` or `pose` fact the batch took OUT.
      for (Change c : applied) {
        const std::string& name = engine_.predicate_name(c.atom.predicate);
        if (c.in || (name != "lonely" && name != "pose")) continue;
        const std::string stamp = "stamp(" + format_term(c.atom.args[0], engine_.symbols()) + ")";
        const auto made = after.premises.find(stamp);
        ASSERT_NE(made, after.premises.end()) << stamp << " was not made";
        model_[stamp] = made->second;
        ++stamps_;
      }
      ASSERT_EQ(after.premises, model_) << "premises differ from the model of the batch";
    } else {
      model_ = after.premises;  // events and rule changes: checked against the fresh engine
    }
    ASSERT_EQ(after, from_scratch(after.premises)) << "differs from a fresh engine";
  }

  std::size_t failed() const { return failed_; }
  std::size_t stamps() const { return stamps_; }
  std::size_t succeeded() const { return succeeded_; }

 private:
  std::mt19937_64 rng_;
  std::vector<Rule> pool_;
  std::vector<UpdateRule> updates_;
  Engine engine_;
  std::map<std::string, std::string> model_;
  std::size_t failed_ = 0;
  std::size_t succeeded_ = 0;
  std::size_t stamps_ = 0;  // change-triggered updates seen to fire in batches
  std::size_t typical_allocations_[4] = {};
};

class FailureInjection : public ::testing::TestWithParam<int> {};

TEST_P(FailureInjection, EveryOperationIsAllOrNothingAndMatchesAFreshEngine) {
  Scenario s(static_cast<std::uint64_t>(GetParam()));
  for (int i = 0; i < 150; ++i) {
    s.step(i % 2 == 1);
    if (::testing::Test::HasFatalFailure()) {
      ADD_FAILURE() << "at operation " << i;
      return;
    }
  }
  // The injection must actually have hit operations, or the test proves nothing.
  EXPECT_GT(s.failed(), 10U);
  EXPECT_GT(s.succeeded(), 50U);
  EXPECT_GT(s.stamps(), 0U);   // the change-triggered update was exercised
  EXPECT_GT(s.replans(), 0U);  // and so was replanning
}

INSTANTIATE_TEST_SUITE_P(Seeds, FailureInjection, ::testing::Range(1, 13));

TEST(BuiltinFailures, AnExceptionOfAnyTypeFromABuiltinIsATestFailureNotAnEscape) {
  Engine e;
  e.builtins().add("weird", 1, [](std::span<const Term>) -> Term { throw NotAStdException{}; });
  e.add_rule(RuleBuilder("uses_weird")
                 .when("p", {var("X")})
                 .test(equal(Expr::call("weird", {ev("X")}), 1))
                 .then("odd", {var("X")}));
  e.add_rule(RuleBuilder("plain").when("p", {var("X")}).then("seen", {var("X")}));
  EXPECT_NO_THROW(e.assert_fact(e.parse_atom("p(1)")));
  EXPECT_TRUE(e.holds(e.parse_atom("seen(1)")));
  EXPECT_FALSE(e.holds(e.parse_atom("odd(1)")));
  ASSERT_EQ(e.runtime_issues().size(), 1U);
  EXPECT_NE(e.runtime_issues()[0].message.find("unknown type"), std::string::npos);
}

}  // namespace
}  // namespace scenekb::engine
