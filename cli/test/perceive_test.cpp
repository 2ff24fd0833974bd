// `scenekb perceive`: a frame in, the segments and their relations out (text or JSON), the
// colour image annotated on request; bad inputs are errors naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::cli {
namespace {

using ::testing::HasSubstr;

class Perceive : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_perceive_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
    // Two boxes apart on the table, seen by the head from its default pose.
    perception::TabletopScene scene;
    const auto box =
        std::make_shared<const perception::TriangleMesh>(perception::make_box({0.08, 0.08, 0.06}));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.0, 0.12, 0.03);
    scene.objects.push_back({1, box, pose, {200, 40, 40}});
    pose.translation() = Eigen::Vector3d(0.05, -0.12, 0.03);
    scene.objects.push_back({2, box, pose, {40, 40, 200}});
    const perception::RenderedFrame f =
        perception::SyntheticCamera().render(scene, perception::Head{}.camera_pose());
    perception::write_rgbd_images((dir_ / "depth.png").string(), (dir_ / "color.png").string(),
                                  f.frame);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  int perceive(std::vector<std::string> extra) {
    std::vector<std::string> args = {"perceive", "--rules", SCENEKB_TABLETOP_RULES};
    args.insert(args.end(), extra.begin(), extra.end());
    std::ostringstream out, err;
    const int status = run(args, out, err);
    out_ = out.str();
    err_ = err.str();
    return status;
  }
  std::vector<std::string> pair() const {
    return {"--depth", (dir_ / "depth.png").string(), "--color", (dir_ / "color.png").string()};
  }

  std::filesystem::path dir_;
  std::string out_, err_;
};

TEST_F(Perceive, AnImagePairGivesItsSegmentsAndTheirRelationsAsJson) {
  std::vector<std::string> args = pair();
  args.push_back("--json");
  ASSERT_EQ(perceive(args), 0) << err_;
  const nlohmann::json doc = nlohmann::json::parse(out_);
  ASSERT_FALSE(doc["table"].is_null());
  ASSERT_EQ(doc["segments"].size(), 2U);
  for (const auto& s : doc["segments"]) {
    EXPECT_EQ(s["centroid"].size(), 3U);
    EXPECT_GT(s["points"].get<long>(), 200);
    // The boxes' tops are 6 cm up: a segment box of about 8 x 8 x 6 cm.
    EXPECT_NEAR(s["extents"][2].get<double>(), 0.06, 0.01);
  }
  EXPECT_TRUE(doc["recognitions"].empty());
  const auto& relations = doc["relations"];
  // Each segment is an object of the world model (unknown until recognised), on the table.
  ASSERT_EQ(doc["objects"].size(), 2U);
  for (const auto& o : doc["objects"]) EXPECT_EQ(o["type"], "unknown");
  EXPECT_EQ(
      relations,
      nlohmann::json::parse(
          R"([{"name": "onTable", "args": ["obj1"]}, {"name": "onTable", "args": ["obj2"]}])"));
}

TEST_F(Perceive, TheTextSaysWhatWasFoundAndTheAnnotatedImageIsWritten) {
  std::vector<std::string> args = pair();
  args.push_back("--annotate");
  args.push_back((dir_ / "seen.png").string());
  ASSERT_EQ(perceive(args), 0) << err_;
  EXPECT_THAT(out_, HasSubstr("segments: 2"));
  EXPECT_THAT(out_, HasSubstr("objects: 2"));
  EXPECT_THAT(out_, HasSubstr("onTable(obj1)"));
  EXPECT_GT(std::filesystem::file_size(dir_ / "seen.png"), 1000U);
}

TEST_F(Perceive, AMissingFileIsAnErrorNamingIt) {
  EXPECT_EQ(perceive({(dir_ / "none.pcd").string()}), 1);
  EXPECT_THAT(err_, HasSubstr("none.pcd"));
  EXPECT_EQ(
      perceive({"--depth", (dir_ / "none.png").string(), "--color", (dir_ / "color.png").string()}),
      1);
  EXPECT_THAT(err_, HasSubstr("none.png"));
  // A directory made PCL's reader loop forever; /dev/zero would be read until memory ends.
  EXPECT_EQ(perceive({dir_.string()}), 1);
  EXPECT_THAT(err_, HasSubstr("not a regular file"));
  EXPECT_EQ(perceive({"/dev/zero"}), 1);
  EXPECT_EQ(perceive({"--depth", "/dev/zero", "--color", (dir_ / "color.png").string()}), 1);
  EXPECT_THAT(err_, HasSubstr("/dev/zero"));
}

TEST_F(Perceive, ASixteenBitImageAsTheColorOneIsRefused) {
  // Read as colour, OpenCV would scale the depth image down to 8 bits without a word.
  EXPECT_EQ(perceive({"--depth", (dir_ / "depth.png").string(), "--color",
                      (dir_ / "depth.png").string()}),
            1);
  EXPECT_THAT(err_, HasSubstr("depth.png: error: a colour image must have 8-bit channels"));
}

TEST_F(Perceive, APngWhoseHeaderClaimsAHugeImageIsRefusedBeforeDecoding) {
  // 5000 x 5000: a few bytes on disc that would decode into 75 MB (a real bomb: gigabytes).
  const std::filesystem::path huge = dir_ / "huge.png";
  {
    std::ofstream out(huge, std::ios::binary);
    const unsigned char head[] = {0x89, 'P',  'N', 'G', '\r', '\n', 0x1a, '\n', 0,    0, 0,
                                  13,   'I',  'H', 'D', 'R',  0,    0,    0x13, 0x88, 0, 0,
                                  0x13, 0x88, 8,   2,   0,    0,    0,    0,    0,    0, 0};
    out.write(reinterpret_cast<const char*>(head), sizeof head);
  }
  EXPECT_EQ(perceive({"--depth", (dir_ / "depth.png").string(), "--color", huge.string()}), 1);
  EXPECT_THAT(err_, HasSubstr("huge.png: error: is 5000x5000, more than the 16777216 pixels"));
}

TEST_F(Perceive, AWrongCommandLineIsAUsageError) {
  EXPECT_EQ(perceive({}), 2);
  EXPECT_THAT(err_, HasSubstr("needs a cloud"));
  EXPECT_EQ(perceive({"--depth", "d.png"}), 2);  // --color missing
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--clustering", "magic"});
  EXPECT_EQ(perceive(args), 2);
}

TEST_F(Perceive, ACameraNumberThatIsNotFiniteOrNotAllNumberIsAUsageError) {
  for (const char* bad : {"nan", "inf", "-inf", "525abc", ""}) {
    std::vector<std::string> args = pair();
    args.insert(args.end(), {"--fx", bad});
    EXPECT_EQ(perceive(args), 2) << bad;
    EXPECT_THAT(err_, HasSubstr("--fx: expects a finite number")) << bad;
  }
  // A number, but not a focal length: the camera's own check says so, under its flag.
  for (const char* bad : {"0", "-525"}) {
    std::vector<std::string> args = pair();
    args.insert(args.end(), {"--fx", bad, "--depth-scale", "0"});
    EXPECT_EQ(perceive(args), 2) << bad;
    EXPECT_THAT(err_, HasSubstr("--fx must be a finite number above 0")) << bad;
    EXPECT_THAT(err_, HasSubstr("--depth-scale must be a finite number above 0")) << bad;
  }
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--cx", "nan", "--cy", "240"});
  EXPECT_EQ(perceive(args), 2);
  EXPECT_THAT(err_, HasSubstr("expects a finite number"));
  args = pair();
  args.insert(args.end(), {"--models", "m.yaml", "--threshold", "1.5"});
  EXPECT_EQ(perceive(args), 2);
  EXPECT_THAT(err_, HasSubstr("--threshold must be within 0..1"));
}

TEST_F(Perceive, ACameraGivenWithACloudIsAUsageErrorNotIgnored) {
  // A PCD file's camera comes from its size (pcd.h): --fx would be silently ignored.
  EXPECT_EQ(perceive({(dir_ / "cloud.pcd").string(), "--fx", "1050"}), 2);
  EXPECT_THAT(err_, HasSubstr("excludes"));
}

TEST_F(Perceive, AnAnnotatedImageThatWouldOverwriteAnInputIsRefused) {
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--annotate", (dir_ / "depth.png").string()});
  EXPECT_EQ(perceive(args), 1);
  EXPECT_THAT(err_, HasSubstr("--annotate would overwrite an input"));
  EXPECT_EQ(perceive({"--depth", (dir_ / "depth.png").string(), "--color",
                      (dir_ / "color.png").string(), "--annotate", ""}),
            2);
}

TEST_F(Perceive, AFileNameThatIsNotUtf8StillGivesValidJson) {
  const std::filesystem::path odd = dir_ / "d\xff\xfe.png";
  std::filesystem::copy_file(dir_ / "depth.png", odd);
  EXPECT_EQ(perceive({"--json", "--depth", odd.string(), "--color", (dir_ / "color.png").string()}),
            0)
      << err_;
  const nlohmann::json doc = nlohmann::json::parse(out_);  // throws if it is not JSON
  EXPECT_EQ(doc["segments"].size(), 2U);
}

TEST_F(Perceive, ABadRuleFileIsReportedBeforeTheFrameIsRead) {
  std::ofstream(dir_ / "bad.yaml") << "rules: [\n";
  std::ostringstream out, err;
  const int status = run({"perceive", "--rules", (dir_ / "bad.yaml").string(), "--depth",
                          "/dev/zero", "--color", (dir_ / "color.png").string()},
                         out, err);
  EXPECT_EQ(status, 1);
  EXPECT_THAT(err.str(), HasSubstr("bad.yaml"));
  EXPECT_THAT(err.str(), ::testing::Not(HasSubstr("/dev/zero")));
}

// The two boxes of the scene as models, with few training views (a second of training).
constexpr const char* kModels = R"(version: 1
models:
  - {name: box_red, type: box, color: red, size: large, box: [0.08, 0.08, 0.06], rgb: [200, 40, 40]}
  - {name: box_blue, type: box, color: blue, size: large, box: [0.08, 0.08, 0.06], rgb: [40, 40, 200]}
views: {azimuths: 8, elevations_deg: [35, 45], distances_m: [0.85, 1.0]}
)";

TEST_F(Perceive, GivenAModelFileItRecognisesTheBoxesAndTellsTheirColors) {
  std::ofstream(dir_ / "models.yaml") << kModels;
  std::vector<std::string> args = pair();
  args.insert(args.end(),
              {"--json", "--models", (dir_ / "models.yaml").string(), "--threshold", "0.9"});
  ASSERT_EQ(perceive(args), 0) << err_;
  const nlohmann::json doc = nlohmann::json::parse(out_);
  std::map<std::string, nlohmann::json> by_model;
  for (const auto& r : doc["recognitions"]) by_model[r["model"].get<std::string>()] = r;
  ASSERT_EQ(by_model.size(), 2U) << doc["recognitions"].dump();
  for (const auto& [name, r] : by_model) {
    EXPECT_EQ(r["color"], name == "box_red" ? "red" : "blue");
    EXPECT_GE(r["similarity"].get<double>(), 0.9);
    EXPECT_GE(r["hs_agreement"].get<double>(), 0.5);
    // In the fitted table's frame: the box's centre is 3 cm above the table.
    EXPECT_NEAR(r["pose"]["position"][2].get<double>(), 0.03, 0.006) << name;
  }
  // The red box is at y = +0.12, to the head's left: left of the blue one in the image.
  EXPECT_LT(by_model["box_red"]["image_box"][0].get<int>(),
            by_model["box_blue"]["image_box"][0].get<int>());
}

TEST_F(Perceive, AnOutputThatCannotBeWrittenIsRefusedBeforeTheFrameIsRead) {
  std::ofstream(dir_ / "models.yaml") << kModels;
  const std::string models = (dir_ / "models.yaml").string();
  // The flag, its value, and the reason given.
  for (const std::vector<std::string>& output :
       {std::vector<std::string>{"--annotate", (dir_ / "nowhere" / "a.png").string(),
                                 "which does not exist"},
        std::vector<std::string>{"--annotate", dir_.string(), "names a directory"},
        std::vector<std::string>{"--save-templates", (dir_ / "models.yaml" / "t.yaml").string(),
                                 "which is not a directory"}}) {
    // The frame is missing: were the output checked after it is read, that would be the error.
    std::vector<std::string> args = {"--depth",  (dir_ / "missing.png").string(),
                                     "--color",  (dir_ / "color.png").string(),
                                     "--models", models};
    args.insert(args.end(), output.begin(), output.begin() + 2);
    EXPECT_EQ(perceive(args), 1) << output[1];
    EXPECT_THAT(err_, HasSubstr(output[1] + ": " + output[0])) << err_;
    EXPECT_THAT(err_, HasSubstr(output[2])) << err_;
    EXPECT_THAT(err_, ::testing::Not(HasSubstr("missing.png")));
  }
}

TEST_F(Perceive, SavedTemplatesLoadAndRecogniseTheSame) {
  std::ofstream(dir_ / "models.yaml") << kModels;
  const std::string models = (dir_ / "models.yaml").string(),
                    templates = (dir_ / "templates.yml.gz").string();
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--json", "--models", models, "--save-templates", templates});
  ASSERT_EQ(perceive(args), 0) << err_;
  const nlohmann::json trained = nlohmann::json::parse(out_)["recognitions"];
  args = pair();
  args.insert(args.end(), {"--json", "--models", models, "--templates", templates});
  ASSERT_EQ(perceive(args), 0) << err_;
  EXPECT_EQ(nlohmann::json::parse(out_)["recognitions"], trained);
  EXPECT_FALSE(trained.empty());
}

TEST_F(Perceive, RecognitionOptionsWithoutAModelFileAreAUsageError) {
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--templates", "t.yml.gz"});
  EXPECT_EQ(perceive(args), 2);
  args = pair();
  args.insert(args.end(), {"--threshold", "0.9"});
  EXPECT_EQ(perceive(args), 2);
}

TEST_F(Perceive, ABadModelFileIsAnErrorAtItsLine) {
  std::ofstream(dir_ / "models.yaml") << "version: 1\nmodels:\n  - {name: a, shape: box}\n";
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--models", (dir_ / "models.yaml").string()});
  EXPECT_EQ(perceive(args), 1);
  EXPECT_THAT(err_, HasSubstr("models.yaml:3:5: error: missing 'type'"));
}

TEST_F(Perceive, OnARealCaptureOfABoxOnABoxTheUpperIsOnTheLower) {
  std::filesystem::path data = std::filesystem::path(SCENEKB_SOURCE_DIR) / ".." / "shared" / "data";
  if (const char* env = std::getenv("SCENEKB_DATA"); env != nullptr && *env != '\0') data = env;
  const auto cloud = data / "mOSD" / "test" / "test18.pcd";
  if (!std::filesystem::exists(cloud)) GTEST_SKIP() << cloud << " not found (see SCENEKB_DATA)";
  ASSERT_EQ(perceive({cloud.string(), "--json"}), 0) << err_;
  const nlohmann::json doc = nlohmann::json::parse(out_);
  ASSERT_EQ(doc["segments"].size(), 2U);
  // Segments are observed left to right in the image; in test18 the upper box's centre is
  // left, so it is the first object.
  EXPECT_EQ(
      doc["relations"],
      nlohmann::json::parse(
          R"([{"name": "on", "args": ["obj1", "obj2"]}, {"name": "onTable", "args": ["obj2"]}])"));
}

// The mOSD captures (or $SCENEKB_DATA), or empty if they are not here.
std::vector<std::filesystem::path> mosd_captures() {
  std::filesystem::path data = std::filesystem::path(SCENEKB_SOURCE_DIR) / ".." / "shared" / "data";
  if (const char* env = std::getenv("SCENEKB_DATA"); env != nullptr && *env != '\0') data = env;
  std::vector<std::filesystem::path> out;
  for (const char* dir : {"test", "learn"}) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(data / "mOSD" / dir, ec))
      if (entry.path().extension() == ".pcd") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// What `perceive` relates, and what `replay` of its recorded observations relates: the
// same, since both are a world model fed the runner's observations.
class RecordedObservations : public Perceive {
 protected:
  // The last step's relations of `replay --json` over the observations perceive recorded,
  // read from stdin ("-") or from the file.
  nlohmann::json replayed_relations(const std::string& recorded, bool from_stdin) {
    std::istringstream in(recorded);
    std::ostringstream out, err;
    const std::filesystem::path file = dir_ / "recorded.jsonl";
    if (!from_stdin) std::ofstream(file) << recorded;
    const int status = run(
        {"replay", "--rules", SCENEKB_TABLETOP_RULES, "--json", from_stdin ? "-" : file.string()},
        out, err, nullptr, &in);
    EXPECT_EQ(status, 0) << err.str();
    const std::string text = out.str();
    const std::size_t last = text.rfind("{\"step\"");
    if (last == std::string::npos) return nullptr;
    return nlohmann::json::parse(text.substr(last))["relations"];
  }
};

TEST_F(RecordedObservations, ReplayedGiveTheRelationsPerceiveGivesOnEveryMosdCapture) {
  const std::vector<std::filesystem::path> captures = mosd_captures();
  if (captures.empty()) GTEST_SKIP() << "the mOSD captures are not found (see SCENEKB_DATA)";
  int with_on = 0;
  for (const std::filesystem::path& cloud : captures) {
    SCOPED_TRACE(cloud.string());
    ASSERT_EQ(perceive({cloud.string(), "--json"}), 0) << err_;
    const nlohmann::json relations = nlohmann::json::parse(out_)["relations"];
    ASSERT_EQ(perceive({cloud.string(), "--observations"}), 0) << err_;
    const std::string recorded = out_;
    EXPECT_EQ(replayed_relations(recorded, true), relations);
    EXPECT_EQ(replayed_relations(recorded, false), relations);
    for (const auto& r : relations) with_on += r["name"] == "on" ? 1 : 0;
  }
  EXPECT_GT(with_on, 5);  // the stacks are there to compare, not only objects on the table
}

TEST_F(RecordedObservations, WithRecognitionsToo) {
  std::ofstream(dir_ / "models.yaml") << kModels;
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--models", (dir_ / "models.yaml").string(), "--threshold", "0.9"});
  args.push_back("--json");
  ASSERT_EQ(perceive(args), 0) << err_;
  const nlohmann::json doc = nlohmann::json::parse(out_);
  ASSERT_EQ(doc["recognitions"].size(), 2U);
  args.back() = "--observations";
  ASSERT_EQ(perceive(args), 0) << err_;
  EXPECT_THAT(out_, HasSubstr(R"("recognition":{"source":"linemod_hs","type":"box")"));
  EXPECT_EQ(replayed_relations(out_, true), doc["relations"]);
  // The boxes are known by their colours: no unknown object is left.
  for (const auto& o : doc["objects"]) EXPECT_NE(o["type"], "unknown") << o.dump();
}

// A relation a user adds in a rule file of their own, named under `export:`, is reported
// with the file's: by perceive, and by replay.
TEST_F(Perceive, AUsersExportedRelationIsReported) {
  std::ofstream(dir_ / "mine.yaml") << "version: 1\ninclude: " << SCENEKB_TABLETOP_RULES << R"(
export: [uncovered]
rules:
  uncovered:
    when:
      - in_scene(?o)
      - not on(_, ?o)
    then: uncovered(?o)
)";
  std::vector<std::string> args = {"perceive", "--rules", (dir_ / "mine.yaml").string()};
  const std::vector<std::string> frame = pair();
  args.insert(args.end(), frame.begin(), frame.end());
  args.emplace_back("--json");
  std::ostringstream out, err;
  ASSERT_EQ(run(args, out, err), 0) << err.str();
  const nlohmann::json relations = nlohmann::json::parse(out.str())["relations"];
  EXPECT_THAT(relations,
              ::testing::Contains(nlohmann::json({{"name", "uncovered"}, {"args", {"obj1"}}})));
  EXPECT_THAT(relations,
              ::testing::Contains(nlohmann::json({{"name", "onTable"}, {"args", {"obj1"}}})));
  args.back() = "--observations";
  std::ostringstream recorded, replayed, replay_err;
  ASSERT_EQ(run(args, recorded, err), 0);
  std::istringstream in(recorded.str());
  ASSERT_EQ(run({"replay", "--rules", (dir_ / "mine.yaml").string(), "--json", "-"}, replayed,
                replay_err, nullptr, &in),
            0)
      << replay_err.str();
  EXPECT_THAT(replayed.str(), HasSubstr(R"({"name":"uncovered","args":["obj1"]})"));
}

TEST_F(Perceive, NoOutputMayOverwriteAnInputWhateverItIsCalled) {
  std::ofstream(dir_ / "models.yaml") << kModels;
  const std::string models = (dir_ / "models.yaml").string();
  // Another spelling of the rule file, and of the model file.
  const std::string rules_again = (dir_ / ".." / dir_.filename() / "r.yaml").string();
  std::filesystem::copy_file(SCENEKB_TABLETOP_RULES, dir_ / "r.yaml");
  for (const std::vector<std::string>& outputs :
       {std::vector<std::string>{"--annotate", rules_again},
        std::vector<std::string>{"--save-templates", (dir_ / "." / "models.yaml").string()},
        std::vector<std::string>{"--annotate", (dir_ / "color.png").string()}}) {
    std::vector<std::string> args = {"perceive", "--rules", (dir_ / "r.yaml").string(), "--models",
                                     models};
    const std::vector<std::string> frame = pair();
    args.insert(args.end(), frame.begin(), frame.end());
    args.insert(args.end(), outputs.begin(), outputs.end());
    std::ostringstream out, err;
    EXPECT_EQ(run(args, out, err), 1) << outputs[0];
    EXPECT_THAT(err.str(), HasSubstr(outputs[0] + " would overwrite an input"));
  }
  EXPECT_GT(std::filesystem::file_size(dir_ / "r.yaml"), 1000U);  // untouched
  // A rule file the given one includes is an input too, through a link of another name.
  std::ofstream(dir_ / "mine.yaml") << "version: 1\ninclude: r.yaml\n";
  std::filesystem::create_symlink(dir_ / "r.yaml", dir_ / "picture.png");
  std::vector<std::string> args = {"perceive", "--rules", (dir_ / "mine.yaml").string(),
                                   "--annotate", (dir_ / "picture.png").string()};
  const std::vector<std::string> frame = pair();
  args.insert(args.end(), frame.begin(), frame.end());
  std::ostringstream out, err;
  EXPECT_EQ(run(args, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("--annotate would overwrite an input (a rule file)"));
  EXPECT_GT(std::filesystem::file_size(dir_ / "r.yaml"), 1000U);
}

}  // namespace
}  // namespace scenekb::cli
