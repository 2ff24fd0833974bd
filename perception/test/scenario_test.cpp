// The scenario file: every field read as written (the issue's example, whole), the defaults,
// a block put back, and every mistake reported at its line and column, all at once.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "scenekb/perception/errors.h"
#include "scenekb/perception/scenario.h"
#include "scenekb/perception/scenario_state.h"

namespace scenekb::perception {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr const char* kModels = R"(version: 1
models:
  - {name: cube_red, type: cube, color: red, size: small, box: [0.05, 0.05, 0.05], rgb: [200, 30, 30]}
  - {name: cube_green, type: cube, color: green, size: small, box: [0.05, 0.05, 0.05], rgb: [30, 180, 30]}
)";

// The issue's example, as a user would write it.
constexpr const char* kExample = R"(version: 1
models: blocks.yaml
rules: my_rules.yaml
camera: {position: [-0.7, 0.0, 0.6], pan_deg: 0, tilt_deg: 40}
render: {noise_scale: 1.0, illumination: 1.0, color_noise: 2.0}
seed: 0
rate_hz: 30
end: 14.0
steps:
  - {t: 0.0, place: {name: a, model: cube_red, position: [0.0, 0.0, 0.025], yaw_deg: 0}}
  - {t: 2.0, place: {name: b, model: cube_green, position: [0.0, 0.0, 0.075], yaw_deg: 3}}
  - {t: 4.0, place: {name: c, box: [0.06, 0.04, 0.03], rgb: [240, 200, 20], position: [0.1, 0.0, 0.015]}}
  - {t: 6.0, remove: b}
  - {t: 7.0, move: {name: a, position: [0.1, 0.1, 0.025], yaw_deg: 20}}
  - {t: 9.0, head: {pan_deg: 25, tilt_deg: 40}}
  - {t: 11.0, light: {illumination: 0.6}}
)";

class Scenarios : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("scenekb_scenario_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
    write(kModels, "blocks.yaml");
    write("version: 1\n", "my_rules.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text, const std::string& name = "scenario.yaml") {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string error(const std::string& text) {
    const std::string path = write(text);
    try {
      (void)read_scenario(path);
    } catch (const PerceptionError& e) {
      return e.what();
    }
    return "no error";
  }
  // A scenario of the given steps, the rest as the example has it.
  static std::string with_steps(const std::string& steps) {
    return "version: 1\nmodels: blocks.yaml\nsteps:\n" + steps;
  }
  fs::path dir_;
};

TEST_F(Scenarios, TheIssuesExampleIsReadFieldByField) {
  const Scenario s = read_scenario(write(kExample));
  EXPECT_EQ(s.models_path, (dir_ / "blocks.yaml").string());
  ASSERT_EQ(s.models.models.size(), 2U);
  EXPECT_EQ(s.rules_path, (dir_ / "my_rules.yaml").string());
  EXPECT_EQ(s.camera.position, Eigen::Vector3d(-0.7, 0.0, 0.6));
  EXPECT_EQ(s.camera.pan_deg, 0);
  EXPECT_EQ(s.camera.tilt_deg, 40);
  EXPECT_EQ(s.render.noise_scale, 1.0);
  EXPECT_EQ(s.render.illumination, 1.0);
  EXPECT_EQ(s.render.color_noise, 2.0);
  EXPECT_EQ(s.seed, 0U);
  EXPECT_EQ(s.rate_hz, 30);
  EXPECT_EQ(s.end, 14.0);
  ASSERT_EQ(s.steps.size(), 7U);

  const auto& a = std::get<Place>(s.steps[0].what);
  EXPECT_EQ(s.steps[0].t, 0.0);
  EXPECT_EQ(s.steps[0].at.line, 10);
  EXPECT_EQ(a.object.name, "a");
  EXPECT_EQ(a.object.model, "cube_red");
  EXPECT_EQ(a.object.color, (Rgb{200, 30, 30}));
  EXPECT_EQ(a.object.extents, Eigen::Vector3d(0.05, 0.05, 0.05));
  EXPECT_NE(a.object.mesh, nullptr);
  EXPECT_EQ(a.position, Eigen::Vector3d(0.0, 0.0, 0.025));
  EXPECT_EQ(std::get<Place>(s.steps[1].what).yaw_deg, 3);

  const auto& c = std::get<Place>(s.steps[2].what);
  EXPECT_EQ(c.object.model, "");  // a shape of its own: segmentation alone sees it
  EXPECT_EQ(c.object.extents, Eigen::Vector3d(0.06, 0.04, 0.03));
  EXPECT_EQ(c.object.color, (Rgb{240, 200, 20}));
  EXPECT_NE(c.object.mesh, nullptr);

  EXPECT_EQ(std::get<Remove>(s.steps[3].what).name, "b");
  const auto& m = std::get<Move>(s.steps[4].what);
  EXPECT_EQ(m.name, "a");
  EXPECT_EQ(m.position, Eigen::Vector3d(0.1, 0.1, 0.025));
  EXPECT_EQ(m.yaw_deg, 20);
  const auto& h = std::get<TurnHead>(s.steps[5].what).head;
  EXPECT_EQ(h.pan_deg, 25);
  EXPECT_EQ(h.tilt_deg, 40);
  EXPECT_EQ(h.position, s.camera.position);  // not given: as it was
  EXPECT_EQ(std::get<Light>(s.steps[6].what).illumination, 0.6);
}

// The example's table at the times between its steps: what is on it, where, under which head
// and light; a block put back keeps its ground-truth id.
TEST_F(Scenarios, TheTableAtATimeIsEveryStepUpToItApplied) {
  const Scenario s = read_scenario(write(kExample));
  auto names = [](const ScenarioState& st) {
    std::vector<std::string> n;
    n.reserve(st.truth.size());
    for (const PlacedObject& o : st.truth) n.push_back(o.name);
    return n;
  };
  EXPECT_EQ(names(state_at(s, 0.0)), std::vector<std::string>{"a"});
  const ScenarioState two = state_at(s, 2.5);
  EXPECT_EQ(names(two), (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(two.scene.objects.size(), 2U);
  EXPECT_EQ(two.scene.objects[1].id, 2);
  EXPECT_NEAR(two.scene.objects[1].pose.translation().z(), 0.075, 1e-12);
  EXPECT_EQ(two.scene.objects[0].color, (Rgb{200, 30, 30}));
  // Rendered from the scenario's head, both blocks are seen, each under its own id.
  const RenderedFrame f = SyntheticCamera().render(two.scene, two.head.camera_pose());
  const std::set<int> seen(f.object_at.begin(), f.object_at.end());
  EXPECT_TRUE(seen.count(1) == 1 && seen.count(2) == 1);
  EXPECT_EQ(names(state_at(s, 6.0)), (std::vector<std::string>{"a", "c"}));
  const ScenarioState moved = state_at(s, 7.0);
  EXPECT_EQ(moved.truth[0].position, Eigen::Vector3d(0.1, 0.1, 0.025));
  EXPECT_EQ(moved.truth[0].yaw_deg, 20);
  const Eigen::Vector3d x_axis = moved.scene.objects[0].pose.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()) * 180 / 3.141592653589793, 20, 1e-9);
  EXPECT_EQ(moved.head.pan_deg, 0);
  EXPECT_EQ(state_at(s, 9.0).head.pan_deg, 25);
  EXPECT_EQ(state_at(s, 10.9).illumination, 1.0);
  const ScenarioState late = state_at(s, 11.0);
  EXPECT_EQ(late.illumination, 0.6);
  EXPECT_EQ(late.steps_done, 7);
  EXPECT_EQ(frame_render_options(s, late, 330).illumination, 0.6);

  // 30 frames a second from 0 to the end, 14 s, both included; each frame its own noise.
  EXPECT_EQ(frame_count(s), 421U);
  EXPECT_DOUBLE_EQ(frame_time(s, 420), 14.0);
  EXPECT_NE(frame_render_options(s, late, 1).seed, frame_render_options(s, late, 2).seed);

  const Scenario back = read_scenario(write(
      with_steps("  - {t: 0, place: {name: a, model: cube_red, position: [0, 0, 0.025]}}\n"
                 "  - {t: 0, place: {name: b, model: cube_green, position: [0.1, 0, 0.025]}}\n"
                 "  - {t: 1, remove: a}\n"
                 "  - {t: 2, place: {name: a, model: cube_red, position: [0.02, 0, 0.025]}}\n")));
  const ScenarioState returned = state_at(back, 2.0);
  EXPECT_EQ(names(returned), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(returned.truth[1].id, 1);  // a's id, as before it went
  EXPECT_TRUE(state_at(back, 1.5).truth.size() == 1 && state_at(back, 1.5).truth[0].name == "b");
}

TEST_F(Scenarios, WhatIsLeftOutTakesItsDefault) {
  const Scenario s = read_scenario(write(
      "version: 1\nsteps:\n  - {t: 1.5, place: {name: x, cylinder: {radius: 0.02, height: 0.06}, "
      "rgb: [1, 2, 3], position: [0, 0, 0.03]}}\n  - {t: 2, move: {name: x, position: [0.1, 0, "
      "0.03]}}\n"));
  EXPECT_EQ(s.models_path, "");
  EXPECT_EQ(s.rules_path, "");  // the tabletop rule file
  EXPECT_EQ(s.camera.position, Head{}.position);
  EXPECT_EQ(s.camera.tilt_deg, Head{}.tilt_deg);
  EXPECT_EQ(s.render.noise_scale, RenderOptions{}.noise_scale);
  EXPECT_EQ(s.seed, 0U);
  EXPECT_EQ(s.rate_hz, 30);
  EXPECT_EQ(s.end, 5.0);  // the last step + 3 s
  const auto& x = std::get<Place>(s.steps[0].what);
  EXPECT_EQ(x.yaw_deg, 0);
  EXPECT_EQ(x.object.extents, Eigen::Vector3d(0.04, 0.04, 0.06));
  EXPECT_FALSE(std::get<Move>(s.steps[1].what).yaw_deg.has_value());  // keeps its yaw
}

TEST_F(Scenarios, ABlockRemovedMayBePlacedAgain) {
  const Scenario s = read_scenario(write(
      with_steps("  - {t: 0, place: {name: a, model: cube_red, position: [0, 0, 0.025]}}\n"
                 "  - {t: 1, remove: a}\n"
                 "  - {t: 2, place: {name: a, model: cube_red, position: [0.02, 0, 0.025]}}\n")));
  ASSERT_EQ(s.steps.size(), 3U);
  EXPECT_EQ(std::get<Place>(s.steps[2].what).position.x(), 0.02);
}

TEST_F(Scenarios, EveryMistakeIsReportedAtItsLineAndColumn) {
  const std::string steps =
      "steps:\n  - {t: 0, place: {name: a, model: cube_red, position: [0, 0, 0.025]}}\n";
  // A scenario's text and the error it must give, at its place.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"version: 2\n" + steps, ":1:1: error: missing 'version: 1'"},
      {"version: 1\nmodel: blocks.yaml\n" + steps,
       ":2:1: error: unknown key 'model' in the scenario"},
      {"version: 1\nseed: 1\nseed: 2\n" + steps, ":3:1: error: a second 'seed' in the scenario"},
      {"version: 1\nmodels: none.yaml\n" + steps, ":2:9: error: models: "},
      {"version: 1\nrules: none.yaml\n" + steps, ":2:8: error: rules: "},
      {"version: 1\nrate_hz: 0\n" + steps, ":2:10: error: rate_hz must be positive"},
      {"version: 1\nrate_hz: 5000\n" + steps, ":2:10: error: rate_hz must be within 0..1000"},
      {"version: 1\nseed: 1.5\n" + steps, ":2:7: error: seed must be a whole number"},
      {"version: 1\nend: 100000\n" + steps, ":2:6: error: end x rate_hz is more than 1000000"},
      {"version: 1\nend: -1\n" + steps, ":2:6: error: end -1 comes before the last step"},
      {"version: 1\ncamera: {tilt_deg: 120}\n" + steps,
       ":2:20: error: tilt_deg must be within -90..90"},
      {"version: 1\ncamera: {zoom: 2}\n" + steps, ":2:10: error: unknown key 'zoom' in camera"},
      {"version: 1\nrender: {illumination: -1}\n" + steps,
       ":2:24: error: illumination must be within 0..10"},
      {"version: 1\nsteps: []\n", ":1:1: error: 'steps' must be a non-empty list"},
      {with_steps("  - {place: {name: a, model: cube_red, position: [0, 0, 0.025]}}\n"),
       ":4:5: error: a step needs its time, t"},
      {with_steps("  - {t: 0, remove: a, light: {illumination: 1}}\n"),
       ":4:5: error: a step needs exactly one of"},
      {with_steps("  - {t: 0, jump: a}\n"), ":4:12: error: unknown key 'jump' in a step"},
      {with_steps("  - {t: 2, light: {illumination: 1}}\n  - {t: 1, light: {illumination: 1}}\n"),
       ":5:9: error: the steps must be in time order: t 1 comes after 2"},
      {with_steps("  - {t: 0, place: {name: a, model: cube_blue, position: [0, 0, 0.025]}}\n"),
       ":4:36: error: the model file "},
      {with_steps(
           "  - {t: 0, place: {name: a, box: [0.05, 0.05, 0.05], position: [0, 0, 0.025]}}\n"),
       ":4:19: error: place 'a' gives its own shape and needs rgb"},
      {with_steps(
           "  - {t: 0, place: {name: a, model: cube_red, box: [0.05, 0.05, 0.05], position: [0, "
           "0, 0.025]}}\n"),
       ":4:19: error: place 'a' needs exactly one of model, box, cylinder"},
      {with_steps("  - {t: 0, place: {name: a, model: cube_red, rgb: [1, 2, 3], position: [0, 0, "
                  "0.025]}}\n"),
       ":4:51: error: rgb goes with a shape of the object's own"},
      {with_steps("  - {t: 0, place: {name: a, model: cube_red, position: [0, 0, -0.1]}}\n"),
       ":4:56: error: a position's z must be within 0..10 m"},
      {with_steps("  - {t: 0, place: {name: a, model: cube_red}}\n"),
       ":4:19: error: missing 'position'"},
      {with_steps("  - {t: 0, place: {name: a, model: cube_red, position: [0, 0, 0.025]}}\n"
                  "  - {t: 1, place: {name: a, model: cube_red, position: [0.1, 0, 0.025]}}\n"),
       ":5:26: error: 'a' is on the table already"},
      {with_steps("  - {t: 0, remove: a}\n"), ":4:20: error: 'a' is not on the table at t 0"},
      {with_steps("  - {t: 0, move: {name: b, position: [0, 0, 0]}}\n"),
       ":4:25: error: 'b' is not on the table at t 0"},
      {with_steps("  - {t: 0, head: {pan_deg: 200}}\n"),
       ":4:28: error: pan_deg must be within -180..180"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string what = error(text);
    EXPECT_THAT(what, HasSubstr("scenario.yaml" + expected)) << text;
  }
}

TEST_F(Scenarios, AllTheMistakesOfAFileAreReportedAtOnce) {
  const std::string what =
      error(with_steps("  - {t: 0, remove: a}\n"
                       "  - {t: 1, head: {tilt_deg: 100}}\n"
                       "  - {t: 2, place: {name: c, model: nothing, position: [0, 0, 0.025]}}\n"));
  EXPECT_THAT(what, HasSubstr("scenario.yaml:4:20: error: 'a' is not on the table"));
  EXPECT_THAT(what, HasSubstr("scenario.yaml:5:29: error: tilt_deg must be within"));
  EXPECT_THAT(what, HasSubstr("scenario.yaml:6:36: error: the model file"));
}

TEST_F(Scenarios, TheModelFilesOwnMistakesAreQuotedWhereTheyAre) {
  write("version: 1\nmodels:\n  - {name: q, type: cube, color: red, size: small}\n", "blocks.yaml");
  const std::string what = error(with_steps("  - {t: 0, light: {illumination: 1}}\n"));
  EXPECT_THAT(what, HasSubstr("blocks.yaml:3:5: error: model 'q' needs exactly one of"));
  EXPECT_THAT(what, HasSubstr("scenario.yaml:2:9: error: the model file cannot be used"));
}

// yaml-cpp bounds its own nesting; the scenario reader reads each level it knows only.
TEST_F(Scenarios, TenThousandNestedListsAreALocatedErrorNotACrash) {
  const std::string deep =
      "version: 1\nsteps: " + std::string(10000, '[') + std::string(10000, ']');
  EXPECT_THAT(error(deep), HasSubstr("scenario.yaml:2:20008: error:"));  // yaml-cpp's own
}

TEST_F(Scenarios, WhatIsNotARegularFileOrTooLargeIsRefused) {
  EXPECT_THROW((void)read_scenario(dir_.string()), PerceptionError);
  std::string huge = "version: 1\n";
  while (huge.size() < (std::size_t{17} << 20)) huge += "# padding " + std::string(100, 'x') + "\n";
  EXPECT_THAT(error(huge), HasSubstr("more than a scenario's 16777216"));
}

}  // namespace
}  // namespace scenekb::perception
