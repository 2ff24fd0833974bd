// Rule sets that recurse through negation are rejected; others get strata.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenekb/engine/engine.h"

namespace scenekb::engine {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(Stratification, RecursionThroughNegationIsRejectedNamingTheCycle) {
  Engine engine;
  engine.add_rule(RuleBuilder("p_from_q")
                      .when("base", {var("X")})
                      .unless("q", {var("X")})
                      .then("p", {var("X")}));
  try {
    engine.add_rule(RuleBuilder("q_from_p").when("p", {var("X")}).then("q", {var("X")}));
    FAIL() << "expected StratificationError";
  } catch (const StratificationError& e) {
    EXPECT_THAT(e.cycle(), ElementsAre("q", "p", "q"));
    EXPECT_THAT(e.what(), HasSubstr("recursion through negation: q -> p -> q"));
  }
}

TEST(Stratification, ARejectedRuleLeavesTheEngineAsItWas) {
  Engine engine;
  engine.add_rule(RuleBuilder("p_from_q")
                      .when("base", {var("X")})
                      .unless("q", {var("X")})
                      .then("p", {var("X")}));
  engine.assert_fact(engine.parse_atom("base(1)"));
  EXPECT_THROW(engine.add_rule(RuleBuilder("q_from_p").when("p", {var("X")}).then("q", {var("X")})),
               StratificationError);
  EXPECT_EQ(engine.rules().size(), 1U);
  EXPECT_TRUE(engine.holds(engine.parse_atom("p(1)")));
  engine.assert_fact(engine.parse_atom("q(1)"));
  EXPECT_FALSE(engine.holds(engine.parse_atom("p(1)")));
}

TEST(Stratification, SelfNegationIsRejected) {
  Engine engine;
  EXPECT_THROW(engine.add_rule(RuleBuilder("liar")
                                   .when("base", {var("X")})
                                   .unless("p", {var("X")})
                                   .then("p", {var("X")})),
               StratificationError);
}

TEST(Stratification, ANegationWithAWildcardInACycleIsRejectedUnderTheUsersRuleName) {
  Engine engine;
  engine.add_rule(RuleBuilder("a").when("b", {var("X")}).then("a", {var("X")}));
  try {
    engine.add_rule(
        RuleBuilder("b_unless_a").when("c", {var("X")}).unless("a", {any()}).then("b", {var("X")}));
    FAIL() << "expected StratificationError";
  } catch (const StratificationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rule 'b_unless_a'"));
  }
}

TEST(Stratification, PositiveRecursionIsAllowedAndSharesAStratum) {
  Engine engine;
  engine.add_rule(
      RuleBuilder("stable_table").when("onTable", {var("X")}).then("stable", {var("X")}));
  engine.add_rule(RuleBuilder("stable_on")
                      .when("on", {var("X"), var("Y")})
                      .when("stable", {var("Y")})
                      .then("stable", {var("X")}));
  EXPECT_EQ(engine.stratum(*engine.find_predicate("stable")), 0);
}

TEST(Stratification, StrataCountNegationsAlongTheLongestPath) {
  Engine engine;
  engine.add_rule(
      RuleBuilder("r1").when("base", {var("X")}).unless("a", {var("X")}).then("b", {var("X")}));
  engine.add_rule(RuleBuilder("r2").when("b", {var("X")}).then("c", {var("X")}));
  engine.add_rule(
      RuleBuilder("r3").when("base", {var("X")}).unless("c", {var("X")}).then("d", {var("X")}));
  EXPECT_EQ(engine.stratum(*engine.find_predicate("a")), 0);
  EXPECT_EQ(engine.stratum(*engine.find_predicate("b")), 1);
  EXPECT_EQ(engine.stratum(*engine.find_predicate("c")), 1);
  EXPECT_EQ(engine.stratum(*engine.find_predicate("d")), 2);
}

}  // namespace
}  // namespace scenekb::engine
