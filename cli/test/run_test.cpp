// `scenekb run SCENARIO`: a construction episode rendered, perceived and fed to the world
// model. Its recorded observations replay to the same KB; --out draws each step's KB where
// the objects are; every step kind runs; bad command lines and outputs are refused first.
// Few frames a step (a rate of 2 Hz), few views: the full experiments are benchmarks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/scenario.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Json = nlohmann::json;

constexpr const char* kModels = R"(version: 1
models:
  - {name: cube_red, type: cube, color: red, size: small, box: [0.05, 0.05, 0.05], rgb: [200, 30, 30]}
  - {name: cube_blue, type: cube, color: blue, size: small, box: [0.05, 0.05, 0.05], rgb: [30, 60, 200]}
views: {azimuths: 8, elevations_deg: [35, 45], distances_m: [0.85, 1.0]}
)";

// Every kind of step: a block placed, one stacked on it, a shape no model knows, a removal,
// a move, the head turned, the light dimmed, and the removed block put back.
constexpr const char* kEveryStep = R"(version: 1
models: blocks.yaml
rate_hz: 2
steps:
  - {t: 0.0, place: {name: a, model: cube_red, position: [0.0, -0.1, 0.025]}}
  - {t: 1.0, place: {name: b, model: cube_blue, position: [0.0, -0.1, 0.075], yaw_deg: 3}}
  - {t: 2.0, place: {name: c, box: [0.06, 0.04, 0.03], rgb: [240, 200, 20], position: [0.05, 0.1, 0.015]}}
  - {t: 3.0, remove: b}
  - {t: 4.0, move: {name: a, position: [0.05, -0.05, 0.025], yaw_deg: 20}}
  - {t: 5.0, head: {pan_deg: 5, tilt_deg: 42}}
  - {t: 6.0, light: {illumination: 0.7}}
  - {t: 7.0, place: {name: b, model: cube_blue, position: [-0.05, 0.0, 0.025]}}
end: 8.5
)";

class Run : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("scenekb_run_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("blocks.yaml", kModels);
    write("episode.yaml", kEveryStep);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  int scenekb(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    const int status = cli::run(args, out, err);
    out_ = out.str();
    err_ = err.str();
    return status;
  }
  int run_episode(std::vector<std::string> extra) {
    std::vector<std::string> args = {"run", path("episode.yaml"), "--rules",
                                     SCENEKB_TABLETOP_RULES};
    args.insert(args.end(), extra.begin(), extra.end());
    return scenekb(args);
  }
  static std::vector<Json> lines(const std::string& text) {
    std::vector<Json> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(Json::parse(line));
    return out;
  }

  fs::path dir_;
  std::string out_, err_;
};

TEST_F(Run, ReplayingTheRecordedObservationsGivesTheSameKbAfterEveryFrame) {
  ASSERT_EQ(run_episode({"--json", "--record", path("obs.jsonl")}), 0) << err_;
  const std::vector<Json> frames = lines(out_);
  ASSERT_EQ(frames.size(), 18U);  // 0, 0.5, ... 8.5 s
  ASSERT_EQ(scenekb({"replay", "--rules", SCENEKB_TABLETOP_RULES, "--json", path("obs.jsonl")}), 0)
      << err_;
  const std::vector<Json> replayed = lines(out_);
  // A frame's observations are consecutive lines of the stream: its KB is the replay's
  // after the last of them.
  std::size_t line = 0;
  std::size_t compared = 0;
  bool saw_objects = false;
  for (const Json& f : frames) {
    line += f["observations"].get<std::size_t>();
    if (f["observations"] == 0) continue;
    ASSERT_LE(line, replayed.size());
    const Json& r = replayed[line - 1];
    EXPECT_EQ(r["step"], line);
    EXPECT_EQ(r["t"], f["t"]);
    EXPECT_EQ(r["objects"], f["objects"]) << "frame " << f["frame"];
    EXPECT_EQ(r["relations"], f["relations"]) << "frame " << f["frame"];
    saw_objects = saw_objects || !f["objects"].empty();
    ++compared;
  }
  EXPECT_EQ(line, replayed.size());
  EXPECT_EQ(compared, frames.size());  // every source runs on every frame by default
  EXPECT_TRUE(saw_objects);
}

TEST_F(Run, EachFrameCarriesTheTruthOfTheTableThen) {
  ASSERT_EQ(run_episode({"--json"}), 0) << err_;
  const std::vector<Json> frames = lines(out_);
  ASSERT_EQ(frames.size(), 18U);
  // t = 3.5: a on the table, b removed, c placed.
  const Json& f = frames[7];
  EXPECT_EQ(f["t"], 3.5);
  EXPECT_EQ(f["step"], 4);
  ASSERT_EQ(f["truth"].size(), 2U);
  EXPECT_EQ(f["truth"][0]["name"], "a");
  EXPECT_EQ(f["truth"][0]["model"], "cube_red");
  EXPECT_EQ(f["truth"][0]["position"], Json::array({0.0, -0.1, 0.025}));
  EXPECT_EQ(f["truth"][1]["name"], "c");
  EXPECT_EQ(f["truth"][1]["model"], "");
  // After the last step, b is back.
  EXPECT_EQ(frames.back()["truth"].size(), 3U);
  EXPECT_EQ(frames.back()["step"], 8);
}

TEST_F(Run, TextShowsTheKbAfterEachStepWithTheStepAndWhereTheFileSaysIt) {
  ASSERT_EQ(run_episode({}), 0) << err_;
  for (const std::string& said :
       {"after step 1 of 8 (" + path("episode.yaml") + ":5:5: place a (cube_red)",
        std::string("remove b"), std::string("move a to (0.050, -0.050, 0.025)"),
        std::string("turn the head to pan 5, tilt 42 degrees"), std::string("light 0.7"),
        std::string("after step 8 of 8")})
    EXPECT_THAT(out_, HasSubstr(said));
  EXPECT_THAT(out_, HasSubstr("truth: a=cube_red@(0.050, -0.050, 0.025)"));
  EXPECT_THAT(out_, HasSubstr(" cube red small confidence"));
}

TEST_F(Run, OutDrawsEachStepsKbWhereItsObjectsAreAndWritesItsJsonAndGraph) {
  ASSERT_EQ(run_episode({"--out", path("out")}), 0) << err_;
  EXPECT_THAT(err_, HasSubstr("scenekb run: step 8 of 8, frame 18 of 18"));
  for (int step = 1; step <= 8; ++step) {
    char stem[8];
    std::snprintf(stem, sizeof stem, "%04d", step);
    for (const char* ext : {".png", ".json", ".dot"})
      EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / (std::string(stem) + ext))) << stem << ext;
  }
  // After step 1 the KB holds the red cube: its outline (green, seen) is drawn about where
  // the camera sees its centre.
  std::ifstream kb_file(dir_ / "out" / "0001.json");
  const Json kb = Json::parse(kb_file);
  ASSERT_EQ(kb["objects"].size(), 1U);
  const perception::RgbdFrame picture = perception::read_color_image(path("out/0001.png"));
  const Eigen::Vector3d centre(kb["objects"][0]["position"][0], kb["objects"][0]["position"][1],
                               kb["objects"][0]["position"][2]);
  const kb::CameraPose camera = perception::Head{}.camera_pose();
  const auto pixel =
      perception::Intrinsics{}.project(camera.world_from_camera().inverse() * centre);
  ASSERT_TRUE(pixel);
  int outline = 0;
  int elsewhere = 0;
  for (int y = 0; y < picture.height; ++y) {
    for (int x = 0; x < picture.width; ++x) {
      const perception::Rgb& c = picture.colors[(static_cast<std::size_t>(y) * picture.width) + x];
      if (!(c[0] == 0 && c[1] == 220 && c[2] == 0)) continue;
      (std::abs(x - pixel->x()) < 40 && std::abs(y - pixel->y()) < 40 ? outline : elsewhere) += 1;
    }
  }
  EXPECT_GT(outline, 80);  // a 5 cm cube is about 40 pixels across at 0.9 m
  EXPECT_EQ(elsewhere, 0);
}

TEST_F(Run, ExplainSaysWhyAFactHoldsAfterTheLastFrameAndAFactThatDoesNotParseIsAUsageError) {
  ASSERT_EQ(run_episode({"--explain", "object(obj1)"}), 0) << err_;
  EXPECT_THAT(out_, HasSubstr("object(obj1)"));
  EXPECT_GT(out_.rfind("object(obj1)"), out_.rfind("after step 8 of 8"));
  EXPECT_EQ(run_episode({"--explain", "on(obj1"}), 2);
  EXPECT_THAT(err_, HasSubstr("<--explain>"));
}

TEST_F(Run, CommandLineOverridesTheScenariosRateAndSeed) {
  ASSERT_EQ(run_episode({"--json", "--rate", "1"}), 0) << err_;
  EXPECT_EQ(lines(out_).size(), 9U);  // 0, 1, ... 8 s
  ASSERT_EQ(run_episode({"--json", "--rate", "1", "--seed", "7"}), 0) << err_;
  const std::string seven = out_;
  ASSERT_EQ(run_episode({"--json", "--rate", "1", "--seed", "7"}), 0) << err_;
  EXPECT_EQ(out_, seven);  // repeated exactly
}

TEST_F(Run, NoClassifierLeavesLineModHsAloneToNameBlocks) {
  const auto sources = [&](const std::string& record) {
    std::map<std::string, int> out;
    std::ifstream in(record);
    for (std::string line; std::getline(in, line);) {
      const Json j = Json::parse(line);
      for (const char* kind : {"recognition", "segment"})
        if (j.contains(kind)) ++out[j[kind]["source"].get<std::string>()];
    }
    return out;
  };
  ASSERT_EQ(run_episode({"--record", path("both.jsonl")}), 0) << err_;
  ASSERT_EQ(run_episode({"--record", path("alone.jsonl"), "--no-classifier"}), 0) << err_;
  const std::map<std::string, int> both = sources(path("both.jsonl")),
                                   alone = sources(path("alone.jsonl"));
  EXPECT_GT(both.count("segment_classifier"), 0U);
  EXPECT_EQ(alone.count("segment_classifier"), 0U);
  EXPECT_GT(alone.count("linemod_hs"), 0U);
  EXPECT_GT(alone.count("segmentation"), 0U);
}

TEST_F(Run, BadRatesAndThresholdsAreUsageErrors) {
  EXPECT_EQ(run_episode({"--rate", "0"}), 2);
  EXPECT_THAT(err_, HasSubstr("--rate must be within 0 < HZ <= 1000"));
  EXPECT_EQ(run_episode({"--rate", "1001"}), 2);
  EXPECT_EQ(run_episode({"--threshold", "1.5"}), 2);
  EXPECT_THAT(err_, HasSubstr("--threshold"));
  // A rate the scenario's length makes more than 10^6 frames.
  write("long.yaml",
        "version: 1\nmodels: blocks.yaml\nend: 2000\nsteps:\n  - {t: 0, light: {illumination: "
        "0.9}}\n");
  EXPECT_EQ(scenekb({"run", path("long.yaml"), "--rate", "1000"}), 2);
  EXPECT_THAT(err_, HasSubstr("more than 10^6 frames"));
}

TEST_F(Run, OutputsThatWouldOverwriteAnInputOrCannotBeFilesAreRefusedFirst) {
  EXPECT_EQ(run_episode({"--record", path("episode.yaml")}), 1);
  EXPECT_THAT(err_, HasSubstr("--record would overwrite an input (the scenario)"));
  EXPECT_EQ(run_episode({"--record", path("blocks.yaml")}), 1);
  EXPECT_THAT(err_, HasSubstr("(the models)"));
  EXPECT_EQ(run_episode({"--record", SCENEKB_TABLETOP_RULES}), 1);
  EXPECT_THAT(err_, HasSubstr("(a rule file)"));
  EXPECT_EQ(run_episode({"--record", dir_.string()}), 1);
  EXPECT_THAT(err_, HasSubstr("--record names a directory"));
  EXPECT_EQ(run_episode({"--out", path("blocks.yaml")}), 1);
  EXPECT_THAT(err_, HasSubstr("--out is not a directory"));
  EXPECT_FALSE(fs::exists(dir_ / "obs.jsonl"));
}

TEST_F(Run, AScenarioMistakeIsReportedAtItsLineAndColumn) {
  write("bad.yaml", "version: 1\nmodels: blocks.yaml\nsteps:\n  - {t: 0, remove: nobody}\n");
  EXPECT_EQ(scenekb({"run", path("bad.yaml")}), 1);
  EXPECT_THAT(err_, HasSubstr(path("bad.yaml") + ":4:"));
  EXPECT_THAT(err_, HasSubstr("nobody"));
}

TEST_F(Run, TemplatesSavedOnceAreLoadedTheNextTimeAndGiveTheSameRun) {
  ASSERT_EQ(run_episode({"--json", "--rate", "1", "--save-templates", path("t.yml.gz")}), 0)
      << err_;
  const std::string trained = out_;
  ASSERT_EQ(run_episode({"--json", "--rate", "1", "--templates", path("t.yml.gz")}), 0) << err_;
  EXPECT_EQ(out_, trained);
}

TEST(ExampleScenarios, EveryExampleIsAScenarioTheReaderTakes) {
  int read = 0;
  for (const auto& entry :
       fs::directory_iterator(fs::path(SCENEKB_SOURCE_DIR) / "examples" / "scenarios")) {
    if (entry.path().filename() == "blocks.yaml") continue;  // the models they name
    const perception::Scenario s = perception::read_scenario(entry.path().string());
    EXPECT_FALSE(s.steps.empty()) << entry.path();
    EXPECT_EQ(s.models.models.size(), 8U) << entry.path();
    ++read;
  }
  EXPECT_EQ(read, 8);
}

}  // namespace
}  // namespace scenekb::cli
