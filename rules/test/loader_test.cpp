// Loading rule files: what a clean file gives, and that problems are all reported.
#include "scenekb/rules/rule_set.h"

#include <gtest/gtest.h>

namespace scenekb::rules {
namespace {

const char* const kTower = R"(version: 1
predicates:
  block: [symbol]
  pose: {args: [symbol, number, number, number], key: 1}
params:
  side: 0.05
  tolerance: 0.01
rules:
  on_table:
    when:
      - pose(?b, _, _, ?z)
      - abs(?z) < $tolerance
    then: onTable(?b)
  on_top_of:
    when:
      - pose(?a, ?xa, ?ya, ?za)
      - pose(?b, ?xb, ?yb, ?zb)
      - ?a != ?b
      - abs(?za - ?zb - $side) < $tolerance
      - abs(?xa - ?xb) < $side and abs(?ya - ?yb) < $side
    then: on(?a, ?b)
  visible:
    when:
      - block(?b)
      - not on(_, ?b)
    then: visible(?b)
)";

TEST(LoaderTest, ACleanFileCompilesToEngineRulesWithLocations) {
  LoadResult r = load_rule_text("tower.yaml", kTower);
  ASSERT_TRUE(r.rules) << format(r.diagnostics, r.sources);
  EXPECT_TRUE(r.diagnostics.empty());
  ASSERT_EQ(r.rules->rules().size(), 3U);
  EXPECT_EQ(r.rules->rules()[1].name, "on_top_of");
  EXPECT_EQ(r.rules->rules()[1].location.line, 14);
  EXPECT_EQ(r.rules->rules()[1].body[3].location.line, 19);
  EXPECT_EQ(r.rules->strata(), 2);
  EXPECT_EQ(r.rules->params().size(), 2U);
}

TEST(LoaderTest, InstalledRulesDeriveInTheEngine) {
  LoadResult r = load_rule_text("tower.yaml", kTower);
  ASSERT_TRUE(r.rules);
  engine::Engine e;
  r.rules->install(e);
  e.assert_fact(e.parse_atom("block(b1)"));
  e.assert_fact(e.parse_atom("block(b2)"));
  e.assert_fact(e.parse_atom("pose(b1, 0.0, 0.0, 0.0)"));
  e.assert_fact(e.parse_atom("pose(b2, 0.0, 0.0, 0.05)"));
  EXPECT_TRUE(e.holds(e.parse_atom("on(b2, b1)")));
  EXPECT_TRUE(e.holds(e.parse_atom("onTable(b1)")));
  EXPECT_TRUE(e.holds(e.parse_atom("visible(b2)")));
  EXPECT_FALSE(e.holds(e.parse_atom("visible(b1)")));
}

TEST(LoaderTest, EveryProblemInAFileIsReportedInOnePass) {
  const char* text = R"(version: 1
predicates:
  pose: [symbol, number, number, number]
params:
  unused: 3
rules:
  a:
    when:
      - pos(?b, _, _, ?z)
    then: low(?b)
  b:
    when:
      - pose(?b, _, _)
    then: low(?c)
)";
  LoadResult r = load_rule_text("bad.yaml", text);
  EXPECT_FALSE(r.rules);
  EXPECT_EQ(r.diagnostics.error_count(), 3U) << format(r.diagnostics, r.sources);
  EXPECT_EQ(r.diagnostics.warning_count(), 1U);
  const std::string out = format(r.diagnostics, r.sources);
  EXPECT_NE(out.find("bad.yaml:9:9: error: unknown predicate 'pos' (did you mean 'pose'?)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("bad.yaml:13:9: error: 'pose' takes 4 arguments, not 3"), std::string::npos)
      << out;
  EXPECT_NE(out.find("bad.yaml:14:15: error: unbound variable '?c' in 'then:'"), std::string::npos)
      << out;
  // In source order, the warning at line 5 first.
  EXPECT_EQ(out.find("bad.yaml:5:3: warning: parameter 'unused' is not used"), 0U) << out;
}

}  // namespace
}  // namespace scenekb::rules
