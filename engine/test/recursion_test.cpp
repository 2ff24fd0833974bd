// Recursion without negation, including cycles of mutual support.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;

class RecursionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    engine.add_rule(RuleBuilder("path_edge")
                        .when("edge", {var("X"), var("Y")})
                        .then("path", {var("X"), var("Y")}));
    engine.add_rule(RuleBuilder("path_step")
                        .when("path", {var("X"), var("Y")})
                        .when("edge", {var("Y"), var("Z")})
                        .then("path", {var("X"), var("Z")}));
  }
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(RecursionTest, TransitiveClosureIsDerived) {
  engine.assert_fact(a("edge(1, 2)"));
  engine.assert_fact(a("edge(2, 3)"));
  engine.assert_fact(a("edge(3, 4)"));
  EXPECT_TRUE(engine.holds(a("path(1, 4)")));
  EXPECT_FALSE(engine.holds(a("path(4, 1)")));
}

TEST_F(RecursionTest, ACycleDoesNotKeepItselfAliveAfterItsEntryIsRemoved) {
  engine.assert_fact(a("edge(0, 1)"));
  engine.assert_fact(a("edge(1, 2)"));
  engine.assert_fact(a("edge(2, 1)"));
  EXPECT_TRUE(engine.holds(a("path(0, 2)")));
  // path(0,1) and path(0,2) support each other through the 1<->2 cycle; without edge(0,1)
  // neither has well-founded support.
  ChangeSet cs = engine.retract_fact(a("edge(0, 1)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-edge(0, 1)", "-path(0, 1)", "-path(0, 2)"}));
  EXPECT_TRUE(engine.holds(a("path(1, 1)")));
}

TEST_F(RecursionTest, AlternativeSupportThroughTheCycleKeepsFactsIn) {
  engine.assert_fact(a("edge(0, 1)"));
  engine.assert_fact(a("edge(0, 2)"));
  engine.assert_fact(a("edge(1, 2)"));
  engine.assert_fact(a("edge(2, 1)"));
  ChangeSet cs = engine.retract_fact(a("edge(0, 1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-edge(0, 1)"}));
  EXPECT_TRUE(engine.holds(a("path(0, 1)")));  // now via 0 -> 2 -> 1
}

TEST_F(RecursionTest, EveryInDerivedFactHasAValidJustification) {
  for (int i = 0; i < 6; ++i) {
    engine.assert_fact(
        engine.parse_atom("edge(" + std::to_string(i) + ", " + std::to_string((i + 1) % 6) + ")"));
  }
  engine.retract_fact(a("edge(3, 4)"));
  for (FactId f : engine.facts()) {
    if (engine.is_premise(f)) continue;
    bool valid = false;
    for (JustificationId j : engine.justifications(f))
      valid = valid || engine.justification(j).valid;
    EXPECT_TRUE(valid) << engine.format(engine.atom(f));
  }
}

}  // namespace
}  // namespace scenekb::engine
