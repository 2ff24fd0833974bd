// explain and the dependency graph.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <boost/graph/topological_sort.hpp>

#include "tower/tower_rules.h"

namespace scenekb::engine {
namespace {

using ::testing::HasSubstr;

class ExplainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    examples::add_tower_rules(engine);
    examples::place(engine, "b1", 0.0, 0.0, 0.0);
    examples::place(engine, "b2", 0.0, 0.0, 0.05);
  }
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(ExplainTest, TheTreeGoesDownToPremisesThroughRecursion) {
  Explanation ex = engine.explain(*engine.find(a("stable(b2)")));
  EXPECT_EQ(ex.root.rule, "stable_on_stable");
  ASSERT_EQ(ex.root.children.size(), 2U);
  EXPECT_EQ(ex.root.children[0].atom, "on(b2, b1)");
  EXPECT_EQ(ex.root.children[1].atom, "stable(b1)");
  EXPECT_EQ(ex.root.children[1].rule, "stable_on_table");
  const std::string text = ex.to_string();
  EXPECT_THAT(text, HasSubstr("stable(b2)  [rule stable_on_stable] with ?A=b2, ?B=b1"));
  EXPECT_THAT(text, HasSubstr("    pose(b1, 0.0, 0.0, 0.0)  [premise]"));
}

TEST_F(ExplainTest, AbsentAntecedentsAreListed) {
  Explanation ex = engine.explain(*engine.find(a("expected_visible(b2)")));
  EXPECT_THAT(ex.root.absent, ::testing::ElementsAre("not covered(b2)"));
}

TEST_F(ExplainTest, ExplainingAnOutFactSaysItDoesNotHold) {
  Explanation ex = engine.explain(*engine.find(a("covered(b2)")));
  EXPECT_EQ(ex.root.kind, ExplanationNode::Kind::kNotHolding);
}

TEST_F(ExplainTest, TheDependencyGraphIsAcyclicAndLinksSupportToFacts) {
  DependencyGraph g = engine.dependency_graph();
  std::size_t facts = 0;
  std::size_t justifications = 0;
  for (auto v : boost::make_iterator_range(boost::vertices(g))) {
    (g[v].kind == DependencyVertex::Kind::kFact ? facts : justifications) += 1;
  }
  EXPECT_GE(facts, engine.fact_count());
  EXPECT_GT(justifications, 0U);
  std::vector<DependencyGraph::vertex_descriptor> order;
  EXPECT_NO_THROW(boost::topological_sort(g, std::back_inserter(order)));
  const std::string dot = to_dot(g);
  EXPECT_THAT(dot, HasSubstr("digraph"));
  EXPECT_THAT(dot, HasSubstr("label=\"on(b2, b1)\""));
  EXPECT_THAT(dot, HasSubstr("label=\"not\""));
}

}  // namespace
}  // namespace scenekb::engine
