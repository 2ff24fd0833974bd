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

TEST_F(FunctionalTest, FunctionalPremisesOfDifferentPredicatesInOneBatchKeepEachOther) {
  // Found by a hostile test: the replacement compared keys without the predicate, so
  // b(y, 5) retracted a(y, 1) and a(z, 1) retracted c(z, 1).
  Engine e;
  for (const char* name : {"a", "b", "c"}) e.declare_functional(name, 2, 1);
  Batch batch;
  for (const char* text : {"a(x, 1)", "a(y, 1)", "b(y, 5)", "c(z, 1)", "a(z, 1)"}) {
    batch.assert_fact(e.parse_atom(text));
  }
  e.apply(batch);
  EXPECT_EQ(testing::in_facts(e),
            (std::set<std::string>{"a(x, 1)", "a(y, 1)", "a(z, 1)", "b(y, 5)", "c(z, 1)"}));
}

TEST_F(FunctionalTest, TheLastValueOfAKeyInABatchWinsInSmallAndLargeBatches) {
  for (int n : {3, 17, 200}) {
    Engine e;
    e.declare_functional("pose", 2, 1);
    e.declare_functional("confidence", 2, 1);
    Batch batch;
    for (int i = 0; i < n; ++i) {
      const std::string key = "o" + std::to_string(i % 5);
      batch.assert_fact(e.parse_atom("pose(" + key + ", " + std::to_string(i) + ")"));
      batch.assert_fact(e.parse_atom("confidence(" + key + ", " + std::to_string(i) + ")"));
    }
    e.apply(batch);
    std::set<std::string> expected;
    for (int i = std::max(0, n - 5); i < n; ++i) {
      const std::string key = "o" + std::to_string(i % 5);
      expected.insert("pose(" + key + ", " + std::to_string(i) + ")");
      expected.insert("confidence(" + key + ", " + std::to_string(i) + ")");
    }
    EXPECT_EQ(testing::in_facts(e), expected) << n << " premises per predicate";
  }
}

TEST_F(FunctionalTest, AKeyOfMoreThan32ArgumentsComparesEveryKeyArgument) {
  // Key masks were 32-bit: `1U << i` past 31 was undefined and the key was ignored.
  Engine e;
  e.declare_functional("wide", 40, 35);
  auto atom = [&](int at34, int at37) {
    std::string text = "wide(";
    for (int i = 0; i < 40; ++i) {
      text += (i ? ", " : "") + std::to_string(i == 34 ? at34 : i == 37 ? at37 : 0);
    }
    return e.parse_atom(text + ")");
  };
  e.assert_fact(atom(1, 1));
  e.assert_fact(atom(2, 1));  // another key: both stay
  EXPECT_TRUE(e.holds(atom(1, 1)));
  EXPECT_TRUE(e.holds(atom(2, 1)));
  e.assert_fact(atom(2, 5));  // same key as atom(2, 1): replaces it
  EXPECT_FALSE(e.holds(atom(2, 1)));
  EXPECT_TRUE(e.holds(atom(2, 5)));
  EXPECT_TRUE(e.holds(atom(1, 1)));
}

TEST_F(FunctionalTest, PredicatesOfMoreThan64ArgumentsAreRefused) {
  EXPECT_THROW(engine.predicate("huge", Engine::kMaxArity + 1), ArityError);
  EXPECT_NO_THROW(engine.predicate("widest", Engine::kMaxArity));
}

TEST_F(FunctionalTest, DeclaringAKeyAsLongAsTheAtomIsRejected) {
  EXPECT_THROW(engine.declare_functional("size", 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace scenekb::engine
