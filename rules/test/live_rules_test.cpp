// Hot reload: a changed rule file applied to a live engine, transactionally.
#include "scenekb/rules/live_rules.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

namespace scenekb::rules {
namespace {

std::string tower(const std::string& tolerance, const std::string& extra_rules = "") {
  return R"(version: 1
predicates:
  block: [symbol]
  pose: {args: [symbol, number, number, number], key: 1}
params:
  side: 0.05
  tolerance: )" +
         tolerance + R"(
rules:
  on_top_of:
    when:
      - pose(?a, ?xa, ?ya, ?za)
      - pose(?b, ?xb, ?yb, ?zb)
      - ?a != ?b
      - abs(?za - ?zb - $side) < $tolerance
    then: on(?a, ?b)
  covered:
    when: on(_, ?b)
    then: covered(?b)
)" + extra_rules;
}

// Writes rule files into a fresh directory, since LiveRules::load reads files.
class LiveRulesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_live_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
    for (const char* a :
         {"block(b1)", "block(b2)", "pose(b1, 0.0, 0.0, 0.0)", "pose(b2, 0.0, 0.0, 0.053)"}) {
      engine_.assert_fact(engine_.parse_atom(a));
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& text) {
    std::string path = (dir_ / "rules.yaml").string();
    std::ofstream(path) << text;
    return path;
  }
  bool holds(const char* atom) { return engine_.holds(engine_.parse_atom(atom)); }
  std::set<std::string> in_set() {
    std::set<std::string> out;
    for (engine::FactId f : engine_.facts()) out.insert(engine_.format(engine_.atom(f)));
    return out;
  }

  std::filesystem::path dir_;
  engine::Engine engine_;
};

TEST_F(LiveRulesTest, TheFirstLoadAppliesTheRulesToTheFactsPresent) {
  LiveRules live(engine_);
  LiveRules::Result r = live.load({write(tower("0.01"))});
  ASSERT_TRUE(r.applied) << format(r.diagnostics, r.sources);
  EXPECT_TRUE(holds("on(b2, b1)"));
  EXPECT_TRUE(r.changes.contains(engine_.parse_atom("covered(b1)"), true));
  EXPECT_EQ(r.added.size(), 2U);
}

TEST_F(LiveRulesTest, AFileWithErrorsChangesNothingAndSaysWhy) {
  LiveRules live(engine_);
  ASSERT_TRUE(live.load({write(tower("0.01"))}).applied);
  const auto before = in_set();
  LiveRules::Result r =
      live.load({write(tower("0.01", "  broken:\n    when: pos(?b)\n    then: x(?b)\n"))});
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(r.changes.empty());
  EXPECT_EQ(in_set(), before);
  EXPECT_NE(format(r.diagnostics, r.sources).find("unknown predicate 'pos'"), std::string::npos);
  EXPECT_EQ(engine_.rules().size(), 2U);
}

TEST_F(LiveRulesTest, AChangedParameterReplacesOnlyTheRulesThatUseIt) {
  LiveRules live(engine_);
  ASSERT_TRUE(live.load({write(tower("0.01"))}).applied);
  ASSERT_TRUE(holds("on(b2, b1)"));
  LiveRules::Result r = live.load({write(tower("0.001"))});  // 3 mm off is now too much
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(r.replaced, std::vector<std::string>{"on_top_of"});
  EXPECT_FALSE(holds("on(b2, b1)"));
  EXPECT_FALSE(holds("covered(b1)"));
  EXPECT_EQ(r.changes.size(), 2U);
  EXPECT_TRUE(r.changes.contains(engine_.parse_atom("on(b2, b1)"), false));
  EXPECT_TRUE(r.changes.contains(engine_.parse_atom("covered(b1)"), false));
}

TEST_F(LiveRulesTest, AReplacedRuleWhoseConclusionsStillHoldReportsNoChange) {
  LiveRules live(engine_);
  ASSERT_TRUE(live.load({write(tower("0.01"))}).applied);
  LiveRules::Result r = live.load({write(tower("0.02"))});
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(r.replaced.size(), 1U);
  EXPECT_TRUE(r.changes.empty());
  EXPECT_TRUE(holds("on(b2, b1)"));
}

TEST_F(LiveRulesTest, ARemovedRuleRetractsExactlyWhatOnlyItSupported) {
  const std::string also = R"(  covered_by_pose:
    when:
      - pose(?a, _, _, ?za)
      - pose(?b, _, _, ?zb)
      - ?za > ?zb + 0.04
    then: covered(?b)
  high:
    when:
      - pose(?a, _, _, ?z)
      - ?z > 0.04
    then: high(?a)
)";
  LiveRules live(engine_);
  ASSERT_TRUE(live.load({write(tower("0.01", also))}).applied);
  ASSERT_TRUE(holds("covered(b1)"));
  ASSERT_TRUE(holds("high(b2)"));
  // Drop `covered` and `high`: covered(b1) keeps its other support, high(b2) has none.
  std::string fewer = tower("0.01", also);
  fewer.erase(fewer.find("  covered:\n"),
              std::string("  covered:\n    when: on(_, ?b)\n    then: covered(?b)\n").size());
  fewer.erase(fewer.find("  high:\n"));
  LiveRules::Result r = live.load({write(fewer)});
  ASSERT_TRUE(r.applied) << format(r.diagnostics, r.sources);
  std::vector<std::string> removed = r.removed;
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{"covered", "high"}));
  EXPECT_TRUE(holds("covered(b1)"));
  EXPECT_FALSE(holds("high(b2)"));
  ASSERT_EQ(r.changes.size(), 1U);
  EXPECT_TRUE(r.changes.contains(engine_.parse_atom("high(b2)"), false));
  EXPECT_TRUE(holds("pose(b2, 0.0, 0.0, 0.053)"));  // premises stay
}

TEST_F(LiveRulesTest, ReloadingAThenBGivesTheSameFactsAsLoadingBFresh) {
  const std::string a = tower("0.001");
  const std::string b = tower(
      "0.01",
      "  high:\n    when:\n      - pose(?a, _, _, ?z)\n      - ?z > 0.04\n    then: high(?a)\n");
  LiveRules live(engine_);
  ASSERT_TRUE(live.load({write(a)}).applied);
  ASSERT_TRUE(live.load({write(b)}).applied);
  engine::Engine fresh;
  for (const char* f :
       {"block(b1)", "block(b2)", "pose(b1, 0.0, 0.0, 0.0)", "pose(b2, 0.0, 0.0, 0.053)"}) {
    fresh.assert_fact(fresh.parse_atom(f));
  }
  LiveRules fresh_live(fresh);
  ASSERT_TRUE(fresh_live.load({write(b)}).applied);
  std::set<std::string> expected;
  for (engine::FactId f : fresh.facts()) expected.insert(fresh.format(fresh.atom(f)));
  EXPECT_EQ(in_set(), expected);
}

TEST_F(LiveRulesTest, AnArityThatContradictsLiveFactsIsRefused) {
  LiveRules live(engine_);
  std::string text = tower("0.01");
  text.replace(text.find("block: [symbol]"), std::string("block: [symbol]").size(),
               "block: [symbol, number]");
  LiveRules::Result r = live.load({write(text)});
  EXPECT_FALSE(r.applied);
  EXPECT_NE(format(r.diagnostics, r.sources).find("a reload cannot change that"),
            std::string::npos);
  EXPECT_TRUE(engine_.rules().empty());
}

// An update that logs a block when it becomes covered (or, `sign` "-", uncovered).
std::string tower_with_log(const std::string& tolerance, const std::string& sign) {
  std::string text = tower(tolerance);
  text.replace(text.find("predicates:\n"), 12, "predicates:\n  logged: [symbol]\n");
  return text + R"(
updates:
  log:
    on: )" +
         sign + R"(covered(?b)
    do: create logged(?b)
)";
}

TEST_F(LiveRulesTest, AReloadsNetChangeTriggersChangeUpdatesOnceNotItsSteps) {
  LiveRules live(engine_);
  ASSERT_TRUE(live.load({write(tower_with_log("0.001", "-"))}).applied);
  ASSERT_FALSE(holds("covered(b1)"));
  // Loosened: covered(b1) goes in; nothing went out, so `-covered` logs nothing.
  LiveRules::Result r = live.load({write(tower_with_log("0.01", "-"))});
  ASSERT_TRUE(r.applied);
  EXPECT_TRUE(holds("covered(b1)"));
  EXPECT_FALSE(holds("logged(b1)"));
  // Replaced by an equal rule (another tolerance that still holds): its conclusions go out
  // and back in within the reload; the net change is none, so nothing is logged.
  r = live.load({write(tower_with_log("0.02", "-"))});
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(r.replaced, std::vector<std::string>{"on_top_of"});
  EXPECT_FALSE(holds("logged(b1)"));
  // Tightened: covered(b1) goes out, and that is logged, in the reload's change set.
  r = live.load({write(tower_with_log("0.001", "-"))});
  ASSERT_TRUE(r.applied);
  EXPECT_TRUE(holds("logged(b1)"));
  EXPECT_TRUE(r.changes.contains(engine_.parse_atom("logged(b1)"), true));
}

TEST_F(LiveRulesTest, TurningAnInTriggerIntoAnOutTriggerReplacesTheUpdate) {
  LiveRules live(engine_);
  ASSERT_TRUE(live.load({write(tower_with_log("0.01", "+"))}).applied);
  LiveRules::Result r = live.load({write(tower_with_log("0.01", "-"))});
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(r.replaced, std::vector<std::string>{"log"});
}

TEST(Fingerprint, DiffersWhenOnlyAConstantsLastDigitDiffers) {
  LoadResult a = load_rule_text("a.yaml", tower("0.01"));
  LoadResult b = load_rule_text("a.yaml", tower("0.0100000001"));
  ASSERT_TRUE(a.rules && b.rules);
  EXPECT_NE(fingerprint(a.rules->rules()[0]), fingerprint(b.rules->rules()[0]));
  EXPECT_EQ(fingerprint(a.rules->rules()[1]), fingerprint(b.rules->rules()[1]));
}

}  // namespace
}  // namespace scenekb::rules
