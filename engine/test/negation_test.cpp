// Negation as failure under truth maintenance: out-lists, wildcards, and strata.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;

class NegationTest : public ::testing::Test {
 protected:
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(NegationTest, AssertingANegatedFactTakesTheDerivationOut) {
  engine.add_rule(RuleBuilder("visible")
                      .when("block", {var("X")})
                      .unless("covered", {var("X")})
                      .then("visible", {var("X")}));
  engine.assert_fact(a("block(b1)"));
  EXPECT_TRUE(engine.holds(a("visible(b1)")));
  ChangeSet cs = engine.assert_fact(a("covered(b1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"+covered(b1)", "-visible(b1)"}));
  cs = engine.retract_fact(a("covered(b1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-covered(b1)", "+visible(b1)"}));
}

TEST_F(NegationTest, AWildcardInANegationMeansNoMatchingFactAtAll) {
  engine.add_rule(RuleBuilder("clear")
                      .when("block", {var("X")})
                      .unless("on", {any(), var("X")})
                      .then("clear", {var("X")}));
  engine.assert_fact(a("block(b1)"));
  engine.assert_fact(a("on(b2, b1)"));
  engine.assert_fact(a("on(b3, b1)"));
  EXPECT_FALSE(engine.holds(a("clear(b1)")));
  engine.retract_fact(a("on(b2, b1)"));
  EXPECT_FALSE(engine.holds(a("clear(b1)")));
  ChangeSet cs = engine.retract_fact(a("on(b3, b1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-on(b3, b1)", "+clear(b1)"}));
}

TEST_F(NegationTest, AVariableOnlyInTheNegationIsExistential) {
  engine.add_rule(RuleBuilder("clear")
                      .when("block", {var("X")})
                      .unless("on", {var("Other"), var("X")})
                      .then("clear", {var("X")}));
  engine.assert_fact(a("block(b1)"));
  EXPECT_TRUE(engine.holds(a("clear(b1)")));
  engine.assert_fact(a("on(b2, b1)"));
  EXPECT_FALSE(engine.holds(a("clear(b1)")));
}

TEST_F(NegationTest, ANegatedDerivedFactIsFinalBeforeItIsJudged) {
  // covered is derived in stratum 0, visible negates it in stratum 1. Replacing the only
  // support of covered(b1) by another in one batch must not flap visible(b1).
  engine.add_rule(RuleBuilder("covered").when("on", {any(), var("X")}).then("covered", {var("X")}));
  engine.add_rule(RuleBuilder("visible")
                      .when("block", {var("X")})
                      .unless("covered", {var("X")})
                      .then("visible", {var("X")}));
  engine.assert_fact(a("block(b1)"));
  engine.assert_fact(a("on(b2, b1)"));
  Batch swap;
  swap.retract_fact(a("on(b2, b1)")).assert_fact(a("on(b3, b1)"));
  ChangeSet cs = engine.apply(swap);
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-on(b2, b1)", "+on(b3, b1)"}));
  EXPECT_FALSE(engine.holds(a("visible(b1)")));
}

TEST_F(NegationTest, ChainsOfNegationAlternateCorrectly) {
  engine.add_rule(
      RuleBuilder("q").when("base", {var("X")}).unless("p", {var("X")}).then("q", {var("X")}));
  engine.add_rule(
      RuleBuilder("r").when("base", {var("X")}).unless("q", {var("X")}).then("r", {var("X")}));
  engine.assert_fact(a("base(1)"));
  EXPECT_TRUE(engine.holds(a("q(1)")));
  EXPECT_FALSE(engine.holds(a("r(1)")));
  ChangeSet cs = engine.assert_fact(a("p(1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"+p(1)", "-q(1)", "+r(1)"}));
  EXPECT_EQ(engine.stratum(*engine.find_predicate("r")), 2);
}

TEST_F(NegationTest, ARuleWithOnlyANegationFiresWhenAdded) {
  engine.add_rule(RuleBuilder("lonely").unless("someone", {}).then("alone", {}));
  EXPECT_TRUE(engine.holds(a("alone")));
  engine.assert_fact(a("someone"));
  EXPECT_FALSE(engine.holds(a("alone")));
}

}  // namespace
}  // namespace scenekb::engine
