// why_not: which condition fails for each candidate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tower/tower_rules.h"

namespace scenekb::engine {
namespace {

using ::testing::HasSubstr;

class WhyNotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    examples::add_tower_rules(engine);
    examples::place(engine, "b1", 0.0, 0.0, 0.0);
    examples::place(engine, "b2", 0.5, 0.0, 0.05);  // far to the side, in the air
  }
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(WhyNotTest, ReportsTheFailingTestWithTheValuesItSaw) {
  WhyNot w = engine.why_not(a("on(b2, b1)"));
  EXPECT_FALSE(w.holds);
  ASSERT_EQ(w.rules.size(), 1U);
  EXPECT_EQ(w.rules[0].rule, "on_top_of");
  EXPECT_FALSE(w.rules[0].derivable);
  ASSERT_EQ(w.rules[0].failures.size(), 1U);
  const WhyNotCandidate& c = w.rules[0].failures[0];
  EXPECT_EQ(c.condition, "abs(?XA - ?XB) < 0.05");
  EXPECT_EQ(c.reason, "0.5 < 0.05 is false");
}

TEST_F(WhyNotTest, ReportsThatNoFactMatchesAPattern) {
  WhyNot w = engine.why_not(a("on(b3, b1)"));
  ASSERT_EQ(w.rules.size(), 1U);
  ASSERT_FALSE(w.rules[0].failures.empty());
  EXPECT_EQ(w.rules[0].failures[0].reason, "no fact matches pose(b3, ?XA, ?YA, ?ZA)");
}

TEST_F(WhyNotTest, ReportsTheFactThatANegationFoundHolding) {
  examples::place(engine, "b3", 0.0, 0.0, 0.05);
  WhyNot w = engine.why_not(a("expected_visible(b1)"));
  ASSERT_EQ(w.rules.size(), 1U);
  ASSERT_EQ(w.rules[0].failures.size(), 1U);
  EXPECT_EQ(w.rules[0].failures[0].condition, "not covered(?B)");
  EXPECT_EQ(w.rules[0].failures[0].reason, "covered(b1) holds");
}

TEST_F(WhyNotTest, SaysWhenNoRuleConcludesThePredicate) {
  WhyNot w = engine.why_not(a("block(b7)"));
  EXPECT_TRUE(w.rules.empty());
  EXPECT_THAT(w.to_string(), HasSubstr("no rule concludes it"));
}

TEST_F(WhyNotTest, SaysWhenTheAtomHolds) {
  WhyNot w = engine.why_not(a("onTable(b1)"));
  EXPECT_TRUE(w.holds);
  ASSERT_EQ(w.rules.size(), 1U);
  EXPECT_TRUE(w.rules[0].derivable);
}

}  // namespace
}  // namespace scenekb::engine

namespace scenekb::engine {
namespace {

TEST(WhyNotWildcard, ANegationWithAWildcardNamesTheFactThatHolds) {
  Engine engine;
  engine.add_rule(RuleBuilder("clear")
                      .when("block", {var("X")})
                      .unless("on", {any(), var("X")})
                      .then("clear", {var("X")}));
  engine.assert_fact(engine.parse_atom("block(b1)"));
  engine.assert_fact(engine.parse_atom("on(b2, b1)"));
  WhyNot w = engine.why_not(engine.parse_atom("clear(b1)"));
  ASSERT_EQ(w.rules.size(), 1U);
  ASSERT_EQ(w.rules[0].failures.size(), 1U);
  EXPECT_EQ(w.rules[0].failures[0].condition, "not on(_, ?X)");
  EXPECT_EQ(w.rules[0].failures[0].reason, "on(b2, b1) holds");
  Explanation ex = engine.explain(*engine.find(engine.parse_atom("block(b1)")));
  EXPECT_EQ(ex.root.kind, ExplanationNode::Kind::kPremise);
}

TEST(WhyNotWildcard, ExplainShowsTheWrittenNegationAndOnlyRealBindings) {
  Engine engine;
  engine.add_rule(RuleBuilder("clear")
                      .when("block", {var("X")})
                      .unless("on", {var("Other"), var("X")})
                      .then("clear", {var("X")}));
  engine.assert_fact(engine.parse_atom("block(b1)"));
  Explanation ex = engine.explain(*engine.find(engine.parse_atom("clear(b1)")));
  EXPECT_THAT(ex.root.absent, ::testing::ElementsAre("not on(?Other, b1)"));
  EXPECT_THAT(ex.root.bindings, ::testing::ElementsAre(Binding{"?X", "b1"}));
}

}  // namespace
}  // namespace scenekb::engine
