// The C++ API used as a hostile caller would: ids it never got, moved-from engines, reserved
// names, non-finite numbers, runaway rules, very deep derivations and very wide joins. Every
// one is a typed exception or a bounded answer, never a crash, and never a changed engine.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <limits>
#include <utility>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using ::testing::HasSubstr;
using testing::in_facts;

Engine tower_engine() {
  Engine e;
  e.add_rule(RuleBuilder("covered").when("on", {any(), var("X")}).then("covered", {var("X")}));
  e.add_rule(RuleBuilder("free")
                 .when("block", {var("X")})
                 .unless("on", {any(), var("X")})
                 .then("free", {var("X")}));
  e.assert_fact(e.parse_atom("block(b1)"));
  e.assert_fact(e.parse_atom("block(b2)"));
  e.assert_fact(e.parse_atom("on(b2, b1)"));
  return e;
}

TEST(InvalidIds, EveryAccessorThrowsInvalidIdErrorForAnIdItNeverIssued) {
  Engine e = tower_engine();
  const FactId fact(123456);
  const JustificationId just(123456);
  const RuleId rule(999);
  const UpdateRuleId update(999);
  const PredicateId pred(999);
  EXPECT_THROW((void)e.atom(fact), InvalidIdError);
  EXPECT_THROW((void)e.justifications(fact), InvalidIdError);
  EXPECT_THROW((void)e.justification(just), InvalidIdError);
  EXPECT_THROW((void)e.explain(fact), InvalidIdError);
  EXPECT_THROW((void)e.rule(rule), InvalidIdError);
  EXPECT_THROW((void)e.stats(rule), InvalidIdError);
  EXPECT_THROW((void)e.remove_rule(rule), InvalidIdError);
  EXPECT_THROW((void)e.update_rule(update), InvalidIdError);
  EXPECT_THROW(e.remove_update_rule(update), InvalidIdError);
  EXPECT_THROW((void)e.predicate_name(pred), InvalidIdError);
  EXPECT_THROW((void)e.arity(pred), InvalidIdError);
  EXPECT_THROW((void)e.stratum(pred), InvalidIdError);
  EXPECT_THROW((void)e.facts(pred), InvalidIdError);
  EXPECT_THROW((void)e.format(Atom{pred, {}}), InvalidIdError);
  EXPECT_THROW((void)e.assert_fact(Atom{pred, {}}), InvalidIdError);
  EXPECT_THROW((void)e.why_not(Atom{pred, {}}), InvalidIdError);
  const Atom foreign{*e.find_predicate("block"), {Term::symbol(SymbolId(77777))}};
  EXPECT_THROW((void)e.format(foreign), InvalidIdError);
  EXPECT_THROW((void)e.assert_fact(foreign), InvalidIdError);
  // Queries that find nothing are answers, not errors.
  EXPECT_FALSE(e.is_in(fact));
  EXPECT_FALSE(e.is_premise(fact));
  EXPECT_FALSE(e.find(Atom{pred, {}}));
}

TEST(InvalidIds, ARemovedRuleIsNoLongerAValidId) {
  Engine e = tower_engine();
  const RuleId covered = *e.find_rule("covered");
  e.remove_rule(covered);
  EXPECT_THROW((void)e.rule(covered), InvalidIdError);
  EXPECT_THROW((void)e.stats(covered), InvalidIdError);
  EXPECT_THROW((void)e.remove_rule(covered), InvalidIdError);
}

TEST(InvalidIds, AJustificationIdDiesWithItsJustification) {
  Engine e = tower_engine();
  const FactId covered = *e.find(e.parse_atom("covered(b1)"));
  const std::vector<JustificationId> js = e.justifications(covered);
  ASSERT_EQ(js.size(), 1U);
  e.retract_fact(e.parse_atom("on(b2, b1)"));
  EXPECT_THROW((void)e.justification(js[0]), InvalidIdError);
}

TEST(MovedFrom, EveryCallOnAMovedFromEngineThrowsInsteadOfCrashing) {
  Engine e = tower_engine();
  Engine other = std::move(e);
  EXPECT_TRUE(other.holds(other.parse_atom("covered(b1)")));
  // NOLINTBEGIN(bugprone-use-after-move,clang-analyzer-cplusplus.Move): the point of the test
  EXPECT_THROW((void)e.facts(), EngineError);
  EXPECT_THROW((void)e.parse_atom("block(b1)"), EngineError);
  EXPECT_THROW((void)e.symbols(), EngineError);
  EXPECT_THROW((void)e.rules(), EngineError);
  EXPECT_THROW((void)e.fact_count(), EngineError);
  EXPECT_THROW((void)e.find_predicate("block"), EngineError);
  EXPECT_THROW((void)e.apply(Batch{}), EngineError);
  // NOLINTEND(bugprone-use-after-move,clang-analyzer-cplusplus.Move)
}

TEST(ReservedNames, TheEnginesOwnPredicatesCannotBeNamedOrAssertedFromOutside) {
  Engine e = tower_engine();  // `free` negates on(_, X): an auxiliary __some: predicate
  EXPECT_THROW((void)e.parse_atom("__some:free#1/1(b1)"), ParseError);
  EXPECT_THROW((void)e.predicate("__some", 1), EngineError);
  EXPECT_THROW(e.add_rule(RuleBuilder("sneaky").when("block", {var("X")}).then("__x", {var("X")})),
               RuleError);
  EXPECT_THROW((void)e.query({Literal::positive({"__some:free#1/1", {var("X")}, {}})}), RuleError);
  // Their ids appear in justifications; asserting through one is refused, reading is fine.
  for (FactId f : e.facts()) {
    EXPECT_FALSE(e.predicate_name(e.atom(f).predicate).starts_with("__"));
  }
  ASSERT_TRUE(e.holds(e.parse_atom("free(b2)")));
  const FactId free = *e.find(e.parse_atom("free(b2)"));
  const JustificationInfo j = e.justification(e.justifications(free)[0]);
  ASSERT_EQ(j.out.size(), 1U);
  const AtomView aux = e.atom(j.out[0]);
  EXPECT_THROW(e.assert_fact(aux.to_atom()), InvalidIdError);
  EXPECT_TRUE(e.holds(e.parse_atom("free(b2)")));
}

TEST(NonFiniteNumbers, AFactNeverHoldsOne) {
  Engine e;
  const PredicateId p = e.predicate("x", 1);
  for (double v : {std::numeric_limits<double>::infinity(), std::nan("")}) {
    EXPECT_THROW(e.assert_fact(Atom{p, {Term::real(v)}}), EngineError);
  }
  // A let that overflows is a runtime issue, not an infinite fact.
  e.add_rule(RuleBuilder("square")
                 .when("x", {var("X")})
                 .let("Y", ev("X") * ev("X"))
                 .then("sq", {var("Y")}));
  e.assert_fact(Atom{p, {Term::real(1e200)}});
  EXPECT_FALSE(e.holds(Atom{*e.find_predicate("sq"), {Term::real(1e200 * 1e200)}}));
  ASSERT_EQ(e.runtime_issues().size(), 1U);
  EXPECT_THAT(e.runtime_issues()[0].message, HasSubstr("not a finite number"));
}

TEST(Limits, ARunawayClosureStopsAtMaxFactsNamesItsRuleAndIsUndone) {
  EngineOptions options;
  options.max_facts = 2000;
  Engine e(options);
  e.add_rule(RuleBuilder("path_base")
                 .when("edge", {var("A"), var("B")})
                 .then("path", {var("A"), var("B")}));
  Batch chain;
  for (int i = 0; i < 100; ++i) {
    chain.assert_fact(
        e.parse_atom("edge(" + std::to_string(i) + ", " + std::to_string(i + 1) + ")"));
  }
  e.apply(chain);
  const auto before = in_facts(e);
  // The transitive closure of a chain of 100 has 5050 paths: past the limit.
  Rule closure = RuleBuilder("path_step")
                     .when("path", {var("A"), var("B")})
                     .when("edge", {var("B"), var("C")})
                     .then("path", {var("A"), var("C")});
  try {
    e.add_rule(closure);
    FAIL() << "no ResourceLimitError";
  } catch (const ResourceLimitError& error) {
    EXPECT_EQ(error.limit(), "max_facts");
    EXPECT_EQ(error.rule(), "path_step");
    EXPECT_THAT(error.what(), HasSubstr("undone"));
  }
  EXPECT_EQ(in_facts(e), before);
  EXPECT_FALSE(e.find_rule("path_step"));
  // Still usable.
  e.assert_fact(e.parse_atom("edge(500, 501)"));
  EXPECT_TRUE(e.holds(e.parse_atom("path(500, 501)")));
}

TEST(Limits, ACrossProductStopsAtMaxJustifications) {
  EngineOptions options;
  options.max_justifications = 5000;
  Engine e(options);
  e.add_rule(RuleBuilder("triples")
                 .when("v", {var("A")})
                 .when("v", {var("B")})
                 .when("v", {var("C")})
                 .then("t", {var("A"), var("B"), var("C")}));
  Batch b;
  for (int i = 0; i < 30; ++i) b.assert_fact(e.parse_atom("v(" + std::to_string(i) + ")"));
  EXPECT_THROW(e.apply(b), ResourceLimitError);
  EXPECT_TRUE(in_facts(e).empty());
}

// A chain d0 <- d1 <- ... <- d{n}: each step a rule application.
Engine deep_chain(int n, const EngineOptions& options = {}) {
  Engine e(options);
  e.add_rule(RuleBuilder("start").when("seed", {var("X")}).then("reach", {var("X")}));
  e.add_rule(RuleBuilder("next")
                 .when("reach", {var("X")})
                 .when("succ", {var("X"), var("Y")})
                 .then("reach", {var("Y")}));
  Batch b;
  b.assert_fact(e.parse_atom("seed(0)"));
  for (int i = 0; i < n; ++i) {
    b.assert_fact(e.parse_atom("succ(" + std::to_string(i) + ", " + std::to_string(i + 1) + ")"));
  }
  e.apply(b);
  return e;
}

TEST(DeepDerivations, ExplainStopsAtItsDepthAndSaysSo) {
  // The depth, not the lines, bounds this one.
  EngineOptions options;
  options.explain_lines = 1'000'000;
  Engine e = deep_chain(20000, options);
  const FactId last = *e.find(e.parse_atom("reach(20000)"));
  const std::string text = e.explain(last).to_string();
  EXPECT_THAT(text, HasSubstr("not shown here"));
  EXPECT_LT(text.size(), 200'000U);  // not 200 MB of indentation
  const std::string deeper = e.explain(last, 500).to_string();
  EXPECT_GT(deeper.size(), text.size());
  // Asking for more than the engine goes is bounded too.
  EXPECT_NO_THROW((void)e.explain(last, std::numeric_limits<std::size_t>::max()));
  // With the default budget of lines, about a screen.
  Engine screen = deep_chain(100);
  const std::string shown =
      screen.explain(*screen.find(screen.parse_atom("reach(100)"))).to_string();
  EXPECT_THAT(shown, HasSubstr("not shown here"));
  EXPECT_LE(std::count(shown.begin(), shown.end(), '\n'), 2 * 40 + 2);
  // Retracting the base of 20000 levels cascades without recursion.
  e.retract_fact(e.parse_atom("seed(0)"));
  EXPECT_FALSE(e.holds(e.parse_atom("reach(20000)")));
}

TEST(WideJoins, WhyNotStopsAtItsBudgetAndSaysSo) {
  EngineOptions options;
  options.why_not_budget = 5000;
  Engine e(options);
  // The test reads every variable, so nothing prunes the 10^8 combinations before it.
  RuleBuilder wide("wide");
  Expr sum = ev("X0");
  for (int i = 0; i < 8; ++i) {
    wide.when("v", {var("X" + std::to_string(i))});
    if (i > 0) sum = sum + ev("X" + std::to_string(i));
  }
  wide.test(sum > 1000);
  e.add_rule(wide.then("w", {var("X0")}));
  Batch b;
  for (int i = 0; i < 10; ++i) b.assert_fact(e.parse_atom("v(" + std::to_string(i) + ")"));
  e.apply(b);
  const WhyNot answer = e.why_not(e.parse_atom("w(3)"));
  ASSERT_EQ(answer.rules.size(), 1U);
  EXPECT_TRUE(answer.rules[0].search_stopped);
  EXPECT_THAT(answer.to_string(), HasSubstr("search stopped"));
}

// p{i+1}(X) :- p{i}(X), and every 100th rule also `not p{i-50}(never)`, which puts p{i+1}
// a stratum above p{i-50}.
std::vector<Rule> chained_rules(int n) {
  std::vector<Rule> rules;
  for (int i = 0; i < n; ++i) {
    RuleBuilder r("r" + std::to_string(i));
    r.when("p" + std::to_string(i), {var("X")});
    if (i % 100 == 0 && i >= 100) r.unless("p" + std::to_string(i - 50), {sym("never")});
    rules.push_back(r.then("p" + std::to_string(i + 1), {var("X")}));
  }
  return rules;
}

TEST(RuleBatches, TenThousandChainedRulesAddInOneStepWithCorrectStrata) {
  const std::vector<Rule> rules = chained_rules(10000);
  Engine e;
  e.add_rules(rules);
  std::vector<int> expected(10001, 0);
  for (int i = 0; i < 10000; ++i) {
    expected[i + 1] = expected[i];
    if (i % 100 == 0 && i >= 100) expected[i + 1] = std::max(expected[i + 1], expected[i - 50] + 1);
  }
  for (int i : {1, 151, 5000, 10000}) {
    EXPECT_EQ(e.stratum(*e.find_predicate("p" + std::to_string(i))), expected[i]) << i;
  }
  e.assert_fact(e.parse_atom("p0(a)"));
  EXPECT_TRUE(e.holds(e.parse_atom("p10000(a)")));
}

TEST(RuleBatches, RulesAddedOneByOneInAnyOrderGetTheStrataOfABatch) {
  std::vector<Rule> rules = chained_rules(400);
  Engine batch;
  batch.add_rules(rules);
  Engine reverse;  // every addition below a rule already present restratifies
  for (auto it = rules.rbegin(); it != rules.rend(); ++it) reverse.add_rule(*it);
  for (int i = 0; i <= 400; ++i) {
    const std::string p = "p" + std::to_string(i);
    EXPECT_EQ(reverse.stratum(*reverse.find_predicate(p)), batch.stratum(*batch.find_predicate(p)))
        << p;
  }
}

TEST(RuleBatches, ABatchWithOneBadRuleAddsNone) {
  Engine e;
  std::vector<Rule> rules{RuleBuilder("good").when("a", {var("X")}).then("b", {var("X")}),
                          RuleBuilder("bad").when("a", {var("X")}).then("c", {var("Y")})};
  EXPECT_THROW(e.add_rules(rules), RuleError);
  EXPECT_TRUE(e.rules().empty());
  std::vector<Rule> twice{RuleBuilder("same").when("a", {var("X")}).then("b", {var("X")}),
                          RuleBuilder("same").when("a", {var("X")}).then("c", {var("X")})};
  EXPECT_THROW(e.add_rules(twice), RuleError);
  EXPECT_TRUE(e.rules().empty());
}

TEST(Queries, AnUnboundTestVariableIsARuleErrorWithNoLocationRatherThanGarbage) {
  // The planner kept a reference to the query's temporary fallback location; the message
  // then read freed stack (ASan with detect_stack_use_after_return shows it).
  Engine e = tower_engine();
  try {
    (void)e.query({Literal::positive({"block", {var("X")}, {}}), Literal::test(ev("Y") > 1)});
    FAIL() << "no RuleError";
  } catch (const RuleError& error) {
    EXPECT_FALSE(error.location().known());
    EXPECT_THAT(error.what(), HasSubstr("?Y"));
  }
}

TEST(Expressions, ACallWithMoreArgumentsThanAnyFunctionTakesIsARuleError) {
  std::vector<Expr> args(70, Expr(1));
  Engine e;
  e.builtins().add("many", -1, [](std::span<const Term>) { return Term::integer(1); });
  EXPECT_THROW(e.add_rule(RuleBuilder("wide")
                              .when("a", {var("X")})
                              .test(equal(Expr::call("many", args), 1))
                              .then("b", {var("X")})),
               RuleError);
}

TEST(Expressions, ATestNestedDeeperThanTheLimitIsARuleError) {
  Expr deep = ev("X");
  for (std::size_t i = 0; i < Engine::kMaxExpressionDepth + 10; ++i) deep = deep + 1;
  Engine e;
  EXPECT_THROW(
      e.add_rule(RuleBuilder("deep").when("a", {var("X")}).test(deep > 0).then("b", {var("X")})),
      RuleError);
}

}  // namespace
}  // namespace scenekb::engine
