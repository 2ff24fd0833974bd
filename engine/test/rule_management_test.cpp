// Adding and removing rules while facts are live.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;
using ::testing::HasSubstr;

class RuleManagementTest : public ::testing::Test {
 protected:
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(RuleManagementTest, ANewRuleAppliesToTheFactsAlreadyPresent) {
  engine.assert_fact(a("on(b2, b1)"));
  auto added = engine.add_rule(
      RuleBuilder("covered").when("on", {any(), var("X")}).then("covered", {var("X")}));
  EXPECT_EQ(changes(engine, added.changes), (std::set<std::string>{"+covered(b1)"}));
}

TEST_F(RuleManagementTest, ANewRecursiveRuleReachesItsFixpoint) {
  engine.assert_fact(a("edge(1, 2)"));
  engine.assert_fact(a("edge(2, 3)"));
  engine.add_rule(
      RuleBuilder("p0").when("edge", {var("X"), var("Y")}).then("path", {var("X"), var("Y")}));
  engine.add_rule(RuleBuilder("p1")
                      .when("path", {var("X"), var("Y")})
                      .when("edge", {var("Y"), var("Z")})
                      .then("path", {var("X"), var("Z")}));
  EXPECT_TRUE(engine.holds(a("path(1, 3)")));
}

TEST_F(RuleManagementTest, RemovingARuleRetractsExactlyWhatOnlyItSupported) {
  engine.add_rule(RuleBuilder("by_on").when("on", {any(), var("X")}).then("covered", {var("X")}));
  auto hidden = engine.add_rule(
      RuleBuilder("by_hidden").when("hidden", {var("X")}).then("covered", {var("X")}));
  engine.assert_fact(a("on(b2, b1)"));
  engine.assert_fact(a("hidden(b1)"));
  engine.assert_fact(a("hidden(b5)"));
  ChangeSet cs = engine.remove_rule(hidden.id);
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-covered(b5)"}));
  EXPECT_TRUE(engine.holds(a("covered(b1)")));
  EXPECT_FALSE(engine.find_rule("by_hidden"));
}

TEST_F(RuleManagementTest, RemovingARuleWithANegationAlsoRemovesItsAuxiliaryRule) {
  auto clear = engine.add_rule(RuleBuilder("clear")
                                   .when("block", {var("X")})
                                   .unless("on", {any(), var("X")})
                                   .then("clear", {var("X")}));
  engine.assert_fact(a("block(b1)"));
  EXPECT_TRUE(engine.holds(a("clear(b1)")));
  ChangeSet cs = engine.remove_rule(clear.id);
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-clear(b1)"}));
  engine.assert_fact(a("on(b2, b1)"));
  EXPECT_TRUE(testing::in_facts(engine) == (std::set<std::string>{"block(b1)", "on(b2, b1)"}));
}

// Found by the failure-injection test: `trusted` loses its only rule, so its stratum drops
// below that of `calm`, which negates it. The fact going OUT must still come before calm's
// derivation is judged.
TEST_F(RuleManagementTest, RemovingTheOnlyRuleOfANegatedPredicateDerivesWhatItBlocked) {
  auto trusted = engine.add_rule(RuleBuilder("trusted")
                                     .when("conf", {var("O")})
                                     .unless("rel", {var("O"), any()})
                                     .then("trusted", {var("O")}));
  engine.add_rule(RuleBuilder("calm")
                      .when("high", {var("O")})
                      .unless("trusted", {var("O")})
                      .then("calm", {var("O")}));
  engine.assert_fact(a("conf(o1)"));
  engine.assert_fact(a("high(o1)"));
  ASSERT_TRUE(engine.holds(a("trusted(o1)")));
  ASSERT_FALSE(engine.holds(a("calm(o1)")));
  ChangeSet cs = engine.remove_rule(trusted.id);
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-trusted(o1)", "+calm(o1)"}));
  EXPECT_TRUE(engine.holds(a("calm(o1)")));
}

TEST_F(RuleManagementTest, ARuleReAddedUnderItsNameMayNegateAPatternOfAnotherShape) {
  // As a reload does: the old rule's negation had one free-standing variable, the new one none.
  auto old = engine.add_rule(RuleBuilder("r")
                                 .when("block", {var("X")})
                                 .unless("on", {any(), var("X")})
                                 .then("clear", {var("X")}));
  engine.assert_fact(a("block(b1)"));
  engine.remove_rule(old.id);
  engine.add_rule(RuleBuilder("r")
                      .when("block", {var("X")})
                      .unless("on", {any(), any()})
                      .then("clear", {var("X")}));
  EXPECT_TRUE(engine.holds(a("clear(b1)")));
  engine.assert_fact(a("on(b2, b3)"));
  EXPECT_FALSE(engine.holds(a("clear(b1)")));
}

TEST_F(RuleManagementTest, DuplicateRuleNamesAreRejected) {
  engine.add_rule(RuleBuilder("r").when("p", {var("X")}).then("q", {var("X")}));
  EXPECT_THROW(engine.add_rule(RuleBuilder("r").when("p", {var("X")}).then("s", {var("X")})),
               RuleError);
}

TEST_F(RuleManagementTest, AnUnboundHeadVariableIsRejectedWithTheRuleLocation) {
  try {
    engine.add_rule(
        RuleBuilder("bad").at({"rules.yaml", 7, 3}).when("p", {var("X")}).then("q", {var("Y")}));
    FAIL();
  } catch (const RuleError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rules.yaml:7:3"));
    EXPECT_THAT(e.what(), HasSubstr("?Y"));
  }
}

TEST_F(RuleManagementTest, AnUnboundTestVariableIsRejected) {
  EXPECT_THROW(
      engine.add_rule(
          RuleBuilder("bad").when("p", {var("X")}).test(ev("Z") < 1).then("q", {var("X")})),
      RuleError);
}

TEST_F(RuleManagementTest, AnUnknownFunctionIsRejected) {
  EXPECT_THROW(engine.add_rule(RuleBuilder("bad")
                                   .when("p", {var("X")})
                                   .test(Expr::call("frobnicate", {ev("X")}))
                                   .then("q", {var("X")})),
               RuleError);
}

TEST_F(RuleManagementTest, ArityMismatchInARuleIsRejectedAndDeclaresNothing) {
  engine.predicate("p", 1);
  EXPECT_THROW(
      engine.add_rule(RuleBuilder("bad").when("p", {var("X"), var("Y")}).then("fresh", {var("X")})),
      ArityError);
  EXPECT_FALSE(engine.find_predicate("fresh"));
}

TEST_F(RuleManagementTest, AssignmentsBindComputedValues) {
  engine.add_rule(RuleBuilder("top")
                      .when("box", {var("B"), var("Z"), var("H")})
                      .let("T", ev("Z") + ev("H"))
                      .then("top", {var("B"), var("T")}));
  engine.assert_fact(a("box(b1, 0.5, 0.25)"));
  EXPECT_TRUE(engine.holds(a("top(b1, 0.75)")));
}

TEST_F(RuleManagementTest, RegisteredBuiltinsAreCalledFromTests) {
  engine.builtins().add("is_even", 1, [](std::span<const Term> args) {
    if (!args[0].is_int()) throw BuiltinError("needs an integer");
    return Term::integer(args[0].as_int() % 2 == 0 ? 1 : 0);
  });
  engine.add_rule(RuleBuilder("even")
                      .when("n", {var("X")})
                      .test(Expr::call("is_even", {ev("X")}))
                      .then("even", {var("X")}));
  engine.assert_fact(a("n(4)"));
  engine.assert_fact(a("n(5)"));
  engine.assert_fact(a("n(x)"));
  EXPECT_TRUE(engine.holds(a("even(4)")));
  EXPECT_FALSE(engine.holds(a("even(5)")));
  ASSERT_EQ(engine.runtime_issues().size(), 1U);
  EXPECT_THAT(engine.runtime_issues()[0].message, HasSubstr("needs an integer"));
  EXPECT_EQ(engine.stats(*engine.find_rule("even")).test_failures, 1U);
}

TEST(RuntimeIssues, IssuesBeyondTheLimitAreCountedNotStored) {
  EngineOptions options;
  options.runtime_issue_limit = 2;
  Engine engine(options);
  engine.add_rule(
      RuleBuilder("half").when("n", {var("X")}).let("H", ev("X") / 2).then("half", {var("H")}));
  for (const char* s : {"n(a)", "n(b)", "n(c)", "n(d)"}) engine.assert_fact(engine.parse_atom(s));
  EXPECT_EQ(engine.runtime_issues().size(), 2U);
  EXPECT_EQ(engine.runtime_issues_dropped(), 2U);
}

}  // namespace
}  // namespace scenekb::engine
