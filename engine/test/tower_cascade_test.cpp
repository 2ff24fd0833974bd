// The design card's cascade: removing the top block of a tower retracts exactly what rested on
// it, through the dependency graph, and nothing else.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"
#include "tower/tower_rules.h"

namespace scenekb::engine {
namespace {

using testing::changes;
using ::testing::ElementsAre;
using testing::in_facts;
using ::testing::IsSupersetOf;

class TowerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    examples::add_tower_rules(engine);
    for (int i = 0; i < 4; ++i) {
      examples::place(engine, "b" + std::to_string(i + 1), 0.3, 0.1, kHeights[i]);
    }
  }
  Atom parse(const char* text) { return engine.parse_atom(text); }
  // Retracts a block's premises, as perception does when the block leaves the scene.
  ChangeSet remove(const std::string& name, double z) {
    Batch batch;
    batch.retract_fact(examples::block(engine, name))
        .retract_fact(examples::pose(engine, name, 0.3, 0.1, z));
    return engine.apply(batch);
  }
  static constexpr double kHeights[4] = {0.0, 0.05, 0.1, 0.15};
  Engine engine;
};

TEST_F(TowerTest, RulesDeriveTheTowerFromPoses) {
  EXPECT_THAT(in_facts(engine),
              IsSupersetOf({"onTable(b1)", "on(b2, b1)", "on(b3, b2)", "on(b4, b3)", "stable(b1)",
                            "stable(b2)", "stable(b3)", "stable(b4)", "covered(b1)", "covered(b2)",
                            "covered(b3)", "expected_visible(b4)"}));
  EXPECT_FALSE(engine.holds(parse("expected_visible(b3)")));
  EXPECT_FALSE(engine.holds(parse("onTable(b2)")));
  EXPECT_FALSE(engine.holds(parse("near(b1, b2)")));
}

TEST_F(TowerTest, RetractingTheTopBlockCascadesExactlyToWhatRestedOnIt) {
  const std::set<std::string> before = in_facts(engine);
  ChangeSet cs = remove("b4", 0.15);

  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-block(b4)", "-pose(b4, 0.3, 0.1, 0.15)", "-on(b4, b3)",
                                   "-stable(b4)", "-expected_visible(b4)", "-covered(b3)",
                                   "+expected_visible(b3)"}));
  // Everything about b1..b3 other than b3's coverage is untouched.
  std::set<std::string> after = in_facts(engine);
  for (const std::string& f : before) {
    bool about_b4 = f.find("b4") != std::string::npos;
    if (!about_b4 && f != "covered(b3)") {
      EXPECT_TRUE(after.count(f)) << f;
    }
  }
  EXPECT_TRUE(engine.holds(parse("on(b3, b2)")));
  EXPECT_TRUE(engine.holds(parse("stable(b3)")));
}

TEST_F(TowerTest, PuttingTheTopBlockBackRestoresTheSameLabels) {
  const std::set<std::string> before = in_facts(engine);
  remove("b4", 0.15);
  examples::place(engine, "b4", 0.3, 0.1, 0.15);
  EXPECT_EQ(in_facts(engine), before);
}

TEST_F(TowerTest, RemovingTheBaseTakesStabilityFromTheWholeTower) {
  ChangeSet cs = remove("b1", 0.0);
  EXPECT_THAT(changes(engine, cs),
              IsSupersetOf({"-on(b2, b1)", "-onTable(b1)", "-stable(b1)", "-stable(b2)",
                            "-stable(b3)", "-stable(b4)", "-covered(b1)"}));
  EXPECT_TRUE(engine.holds(parse("on(b4, b3)")));  // still stacked, just not supported
}

TEST_F(TowerTest, MovingTheBaseWithinToleranceReportsOnlyThePoseChange) {
  ChangeSet cs = engine.assert_fact(examples::pose(engine, "b1", 0.301, 0.1, 0.0));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-pose(b1, 0.3, 0.1, 0.0)", "+pose(b1, 0.301, 0.1, 0.0)"}));
}

TEST_F(TowerTest, ExplainNamesTheRuleAndTheValuesTheTestsSaw) {
  auto f = engine.find(parse("on(b4, b3)"));
  ASSERT_TRUE(f);
  Explanation ex = engine.explain(*f);
  EXPECT_EQ(ex.root.kind, ExplanationNode::Kind::kDerived);
  EXPECT_EQ(ex.root.rule, "on_top_of");
  ASSERT_EQ(ex.root.children.size(), 2U);
  EXPECT_EQ(ex.root.children[0].kind, ExplanationNode::Kind::kPremise);
  EXPECT_THAT(ex.root.bindings, ::testing::Contains(Binding{"?A", "b4"}));
  ASSERT_EQ(ex.root.tests.size(), 4U);
  EXPECT_EQ(ex.root.tests[0].expression, "?A != ?B");
  EXPECT_THAT(ex.root.tests[0].operands, ElementsAre("b4", "b3"));
  EXPECT_EQ(ex.root.tests[0].evaluated, "b4 != b3");
  EXPECT_EQ(ex.root.tests[0].result, "true");
  EXPECT_THAT(ex.root.tests[1].evaluated, ::testing::EndsWith(" < 0.01"));  // ~1e-17 < 0.01
}

}  // namespace
}  // namespace scenekb::engine
