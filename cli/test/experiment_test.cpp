// `scenekb experiment`: the generated trials are scenarios the reader takes, as the paper
// describes them; a small run writes its table, CSV, plot and scenarios; bad seeds are
// usage errors. (The experiments themselves, on ten seeds at 30 Hz, are a benchmark:
// docs/results.md.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <variant>

#include "cli.h"
#include "experiment_trials.h"
#include "scenekb/perception/scenario.h"

namespace scenekb::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Experiment : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("scenekb_experiment_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every trial written out and read back as a scenario.
  std::vector<perception::Scenario> scenarios(const std::vector<Trial>& trials) const {
    std::vector<perception::Scenario> out;
    for (const Trial& t : trials) {
      const fs::path p = dir_ / (t.name() + ".yaml");
      std::ofstream(p) << t.scenario;
      out.push_back(perception::read_scenario(p.string()));
    }
    return out;
  }
  TrialInputs inputs() const {
    return {std::string(SCENEKB_SOURCE_DIR) + "/examples/scenarios/blocks.yaml", {0, 1, 2}, 30};
  }

  int scenekb(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    const int status = cli::run(args, out, err);
    out_ = out.str();
    err_ = err.str();
    return status;
  }

  fs::path dir_;
  std::string out_, err_;
};

template <class Step>
int count(const perception::Scenario& s) {
  int n = 0;
  for (const perception::ScenarioStep& step : s.steps) n += std::holds_alternative<Step>(step.what);
  return n;
}

TEST_F(Experiment,
       RegistrationRowsAreSixTouchingCubesInFourLayoutsWithAndWithoutTheExemptionAndTheClassifier) {
  const std::vector<Trial> trials = registration_trials(inputs());
  ASSERT_EQ(trials.size(), 4U * 4U * 3U);
  for (const perception::Scenario& s : scenarios(trials)) {
    ASSERT_EQ(count<perception::Place>(s), 6);
    // Touching: each block 5 to 5.3 cm from the one before; a diagonal corner to corner,
    // its sideways offsets (2 mm each) along one axis: 6.9 to 7.6 cm.
    for (std::size_t k = 1; k < 6; ++k) {
      const auto& a = std::get<perception::Place>(s.steps[k - 1].what).position;
      const auto& b = std::get<perception::Place>(s.steps[k].what).position;
      const double d = (a - b).norm();
      EXPECT_TRUE((d > 0.05 && d < 0.053) || (d > 0.069 && d < 0.076)) << s.path << " " << d;
    }
  }
  // A layout's variants, three seeds each: both sources with and without the exemption,
  // then LINE-MOD&HS alone (the paper's perception) with and without it.
  EXPECT_FALSE(trials[3].segmentation_exemption);
  EXPECT_TRUE(trials[3].segment_classifier);
  EXPECT_EQ(trials[3].variant, "horizontal no exemption");
  EXPECT_TRUE(trials[6].segmentation_exemption);
  EXPECT_FALSE(trials[6].segment_classifier);
  EXPECT_EQ(trials[6].variant, "horizontal linemod_hs alone");
  EXPECT_FALSE(trials[9].segmentation_exemption);
  EXPECT_FALSE(trials[9].segment_classifier);
  EXPECT_EQ(trials[9].variant, "horizontal linemod_hs alone no exemption");
  EXPECT_EQ(trials[12].variant, "away");
}

TEST_F(Experiment, StacksPutEachCubeOnTheOneBelow) {
  for (const perception::Scenario& s : scenarios(stack_trials(inputs()))) {
    ASSERT_EQ(count<perception::Place>(s), 6);
    for (std::size_t k = 0; k < 6; ++k)
      EXPECT_NEAR(std::get<perception::Place>(s.steps[k].what).position.z(), 0.025 + 0.05 * k,
                  1e-9);
  }
}

TEST_F(Experiment, IdentityRegistersSevenObjectsRemovesThemAllAndPutsEachBackTwoCentimetresOff) {
  const std::vector<Trial> trials = identity_trials(inputs());
  ASSERT_EQ(trials.size(), 6U);
  for (const perception::Scenario& s : scenarios(trials)) {
    EXPECT_EQ(count<perception::Place>(s), 14);
    EXPECT_EQ(count<perception::Remove>(s), 7);
    EXPECT_EQ(count<perception::Light>(s), s.path.find("dimmed") != std::string::npos ? 1 : 0);
    std::map<std::string, Eigen::Vector3d> first;
    for (const perception::ScenarioStep& step : s.steps) {
      const auto* p = std::get_if<perception::Place>(&step.what);
      if (p == nullptr) continue;
      if (!first.count(p->object.name)) {
        first[p->object.name] = p->position;
      } else {
        EXPECT_NEAR((p->position - first[p->object.name]).norm(), 0.02, 1e-3);
      }
    }
  }
}

TEST_F(Experiment, ThresholdTrialsAddClutterNoModelKnowsAndLowerTheThreshold) {
  const std::vector<Trial> trials = threshold_trials(inputs());
  ASSERT_EQ(trials.size(), 4U * 3U);
  EXPECT_EQ(trials.back().threshold, 0.80);
  const perception::Scenario s = scenarios({trials.front()}).front();
  int clutter = 0;
  for (const perception::ScenarioStep& step : s.steps)
    if (const auto* p = std::get_if<perception::Place>(&step.what))
      clutter += p->object.model.empty() ? 1 : 0;
  EXPECT_EQ(clutter, 3);
}

TEST_F(Experiment, ASmallRunWritesItsTableCsvPlotAndScenarios) {
  std::ofstream(dir_ / "cubes.yaml") << R"(version: 1
models:
  - {name: cube_red, type: cube, color: red, size: small, box: [0.05, 0.05, 0.05], rgb: [200, 30, 30]}
  - {name: cube_green, type: cube, color: green, size: small, box: [0.05, 0.05, 0.05], rgb: [30, 170, 40]}
  - {name: cube_blue, type: cube, color: blue, size: small, box: [0.05, 0.05, 0.05], rgb: [30, 60, 200]}
views: {azimuths: 8, elevations_deg: [35, 45], distances_m: [0.85, 1.0]}
)";
  const fs::path out = dir_ / "out";
  ASSERT_EQ(scenekb({"experiment", "stacks", "--seeds", "3", "--rate", "2", "--jobs", "1",
                     "--models", (dir_ / "cubes.yaml").string(), "--rules", SCENEKB_TABLETOP_RULES,
                     "--out", out.string()}),
            0)
      << err_;
  EXPECT_THAT(out_, HasSubstr("## Stacks"));
  EXPECT_THAT(out_, HasSubstr("| 6 | "));
  EXPECT_THAT(err_, HasSubstr("2 of 2 trials"));
  std::ifstream csv(out / "stacks.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) rows += 1;
  EXPECT_EQ(rows, 1 + 2 * 6);  // a header, then each variant's six steps
  EXPECT_TRUE(fs::is_regular_file(out / "stacks.md"));
  EXPECT_GT(fs::file_size(out / "stacks.png"), 1000U);
  EXPECT_TRUE(fs::is_regular_file(out / "scenarios" / "stacks-stack-seed3.yaml"));
  EXPECT_TRUE(fs::is_regular_file(out / "rules" / "tabletop_not_exempt_0.95.yaml"));
}

TEST_F(Experiment, SeedsThatAreNotSeedsOrRangesAreUsageErrors) {
  for (const char* seeds : {"5-3", "abc", "1,,2", "0-20000", ""}) {
    EXPECT_EQ(scenekb({"experiment", "stacks", "--seeds", seeds, "--out", dir_.string()}), 2)
        << seeds;
    EXPECT_THAT(err_, HasSubstr("--seeds")) << seeds;
  }
}

}  // namespace
}  // namespace scenekb::cli
