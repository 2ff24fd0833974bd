// Engine::describe_plans: what `check --plan` prints, from the plans the engine holds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "scenekb/engine/engine.h"

namespace scenekb::engine {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

Rule near_rule(Expr test) {
  return RuleBuilder("near")
      .when("p", {var("A"), var("XA"), var("YA")})
      .when("p", {var("B"), var("XB"), var("YB")})
      .test(std::move(test))
      .then("near", {var("A"), var("B")});
}

Expr dx() { return ev("XA") - ev("XB"); }
Expr dy() { return ev("YA") - ev("YB"); }

TEST(DescribePlans, ASquaredDistanceShowsTheBandsItGivesAndTheGrid) {
  Engine engine;
  engine.add_rule(near_rule(dx() * dx() + dy() * dy() < 0.07 * 0.07));
  const std::vector<PlanDescription> plans = engine.describe_plans();
  ASSERT_EQ(plans.size(), 2U);  // from a new p(?a, ...) and from a new p(?b, ...)
  EXPECT_EQ(plans[0].owner, "rule near");
  EXPECT_THAT(plans[0].start, HasSubstr("from a new p(?A, ?XA, ?YA)"));
  const PlanStep& scan = plans[0].steps.at(0);
  EXPECT_EQ(scan.kind, PlanStep::Kind::kScan);
  EXPECT_THAT(scan.access, HasSubstr("grid of 0.07 x 0.07 cells"));
  EXPECT_THAT(scan.notes, Contains(HasSubstr("band ?XA - 0.07 <= ?XB <= ?XA + 0.07")));
  EXPECT_THAT(plans[0].to_string(), HasSubstr("2. test (?XA - ?XB) * (?XA - ?XB)"));
}

TEST(DescribePlans, AScanOfEveryFactSaysWhyItsTestGivesNoBand) {
  Engine engine;
  engine.add_rule(near_rule(Expr::call("cos", {dx()}) > std::cos(0.05)));
  const std::vector<PlanDescription> plans = engine.describe_plans();
  const PlanStep& scan = plans.at(0).steps.at(0);
  EXPECT_EQ(scan.access, "every fact");
  EXPECT_THAT(scan.notes, Contains(HasSubstr("no band from cos(?XA - ?XB) > ")));
  EXPECT_THAT(scan.notes, Contains(HasSubstr("follows from its shape")));
}

TEST(DescribePlans, ATestReadingAVariableBoundLaterSaysSo) {
  Engine engine;
  engine.add_rule(RuleBuilder("reach")
                      .when("p", {var("A"), var("XA"), var("YA")})
                      .when("p", {var("B"), var("XB"), var("YB")})
                      .when("r", {var("B"), var("R")})
                      .test(Expr::call("abs", {dx()}) < ev("R"))
                      .then("reach", {var("A"), var("B")}));
  // From a new p(?a, ...): p(?b, ...) comes before r(?b, ?r), so ?r is not known there.
  bool said = false;
  for (const PlanDescription& d : engine.describe_plans()) {
    for (const PlanStep& s : d.steps) {
      for (const std::string& n : s.notes) said = said || n.find("reads ?R, bound later") != n.npos;
    }
  }
  EXPECT_TRUE(said);
}

// Two symbols compared by a test are a join, not a range: no ordered index for them (its facts
// would all sit among the unordered ones, walked on every change).
TEST(DescribePlans, AnEqualityOfTwoVariablesGivesNoBand) {
  Engine engine;
  engine.add_rule(RuleBuilder("same_colour")
                      .when("colour", {var("A"), var("T")})
                      .when("colour", {var("B"), var("U")})
                      .test(equal(ev("T"), ev("U")))
                      .then("same_colour", {var("A"), var("B")}));
  const std::vector<PlanDescription> plans = engine.describe_plans();
  EXPECT_EQ(plans.at(0).steps.at(0).access, "every fact");
}

TEST(DescribePlans, UpdatesArePlansToo) {
  Engine engine;
  engine.add_update_rule(UpdateRuleBuilder("seen")
                             .on("saw", {var("O")})
                             .when("p", {var("O"), any(), any()})
                             .assert_fact("seen", {ev("O")})
                             .build());
  const std::vector<PlanDescription> plans = engine.describe_plans();
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_EQ(plans[0].owner, "update seen");
  EXPECT_THAT(plans[0].start, HasSubstr("from its trigger saw(?O)"));
  EXPECT_THAT(plans[0].steps.at(0).access, HasSubstr("hash index on ?O"));
}

}  // namespace
}  // namespace scenekb::engine
