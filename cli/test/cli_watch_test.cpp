// `scenekb eval --watch`: a saved rule file is reloaded and its change set printed.
#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.h"

namespace scenekb::cli {
namespace {

std::string rules_with(const char* tolerance) {
  return std::string(R"(version: 1
predicates:
  pose: {args: [symbol, number, number, number], key: 1}
params:
  tolerance: )") +
         tolerance + R"(
rules:
  on_top_of:
    when:
      - pose(?a, _, _, ?za)
      - pose(?b, _, _, ?zb)
      - abs(?za - ?zb - 0.05) < $tolerance
    then: on(?a, ?b)
)";
}

class WatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_watch_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
    rules_ = (dir_ / "rules.yaml").string();
    facts_ = (dir_ / "facts.yaml").string();
    std::ofstream(rules_) << rules_with("0.01");
    std::ofstream(facts_) << "facts:\n  - pose(b1, 0, 0, 0.0)\n  - pose(b2, 0, 0, 0.053)\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Saves `text` as the rule file with a later modification time than before.
  void save(const std::string& text) {
    const auto before = std::filesystem::last_write_time(rules_);
    std::ofstream(rules_) << text;
    std::filesystem::last_write_time(rules_, before + std::chrono::seconds(2));
  }

  std::filesystem::path dir_;
  std::string rules_;
  std::string facts_;
};

TEST_F(WatchTest, SavingTheRuleFilePrintsTheChangeSetOfTheReload) {
  WatchControl control;
  control.interval = std::chrono::milliseconds(1);
  control.keep_watching = [&](int tick) {
    if (tick == 2) save(rules_with("0.001"));  // on(b2, b1) no longer holds
    if (tick == 5) save(rules_with("0.01"));   // and again
    return tick < 8;
  };
  std::ostringstream out;
  std::ostringstream err;
  const int status =
      run({"eval", "--rules", rules_, "--facts", facts_, "--watch"}, out, err, &control);
  EXPECT_EQ(status, 0) << err.str();
  EXPECT_EQ(out.str(),
            "on(b2, b1)\n"
            "pose(b1, 0, 0, 0.0)\n"
            "pose(b2, 0, 0, 0.053)\n"
            "reload: 0 added, 1 changed, 0 removed, 1 facts changed\n"
            "- on(b2, b1)\n"
            "reload: 0 added, 1 changed, 0 removed, 1 facts changed\n"
            "+ on(b2, b1)\n");
}

TEST_F(WatchTest, ASaveWithErrorsIsReportedAndTheRulesInEffectStay) {
  WatchControl control;
  control.interval = std::chrono::milliseconds(1);
  control.keep_watching = [&](int tick) {
    if (tick == 2)
      save(rules_with("0.01") + "  bad:\n    when: pos(?b, _, _, _)\n    then: x(?b)\n");
    return tick < 5;
  };
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(run({"eval", "--rules", rules_, "--facts", facts_, "--watch"}, out, err, &control), 0);
  EXPECT_EQ(out.str(), "on(b2, b1)\npose(b1, 0, 0, 0.0)\npose(b2, 0, 0, 0.053)\n");
  EXPECT_NE(err.str().find("unknown predicate 'pos'"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("reload refused: the rules in effect are unchanged"), std::string::npos);
}

}  // namespace
}  // namespace scenekb::cli
