// Functional premises: one value per key, replaced in one step; rules read only what they name.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;

class FunctionalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    engine.declare_functional("pose", 2, 1);
    engine.declare_functional("confidence", 2, 1);
    engine.add_rule(RuleBuilder("high")
                        .when("pose", {var("O"), var("Z")})
                        .test(ev("Z") > 0.1)
                        .then("raised", {var("O")}));
  }
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(FunctionalTest, ANewValueReplacesTheOldInOneStep) {
  engine.assert_fact(a("pose(b1, 0.0)"));
  ChangeSet cs = engine.assert_fact(a("pose(b1, 0.5)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-pose(b1, 0.0)", "+pose(b1, 0.5)", "+raised(b1)"}));
  EXPECT_FALSE(engine.holds(a("pose(b1, 0.0)")));
}

TEST_F(FunctionalTest, KeysAreIndependent) {
  engine.assert_fact(a("pose(b1, 0.0)"));
  engine.assert_fact(a("pose(b2, 0.0)"));
  EXPECT_TRUE(engine.holds(a("pose(b1, 0.0)")));
  EXPECT_TRUE(engine.holds(a("pose(b2, 0.0)")));
}

TEST_F(FunctionalTest, AReplacementThatKeepsADerivedFactTrueReportsNoChangeForIt) {
  engine.assert_fact(a("pose(b1, 0.5)"));
  ChangeSet cs = engine.assert_fact(a("pose(b1, 0.6)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-pose(b1, 0.5)", "+pose(b1, 0.6)"}));
  EXPECT_TRUE(engine.holds(a("raised(b1)")));
}

TEST_F(FunctionalTest, ChangingConfidenceDoesNotEvaluateRulesThatReadOnlyPose) {
  engine.assert_fact(a("pose(b1, 0.5)"));
  const RuleId high = *engine.find_rule("high");
  const RuleStats before = engine.stats(high);
  engine.assert_fact(a("confidence(b1, 10)"));
  engine.assert_fact(a("confidence(b1, 20)"));
  engine.assert_fact(a("confidence(b1, 30)"));
  EXPECT_EQ(engine.stats(high).activations, before.activations);
  EXPECT_EQ(engine.stats(high).candidates, before.candidates);
  engine.assert_fact(a("pose(b1, 0.7)"));
  EXPECT_GT(engine.stats(high).activations, before.activations);
}

TEST_F(FunctionalTest, DeclaringAKeyAsLongAsTheAtomIsRejected) {
  EXPECT_THROW(engine.declare_functional("size", 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace scenekb::engine
