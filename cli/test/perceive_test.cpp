// `scenekb perceive`: a frame in, the segments and their relations out (text or JSON), the
// colour image annotated on request; bad inputs are errors naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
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
           ("scenekb_perceive_" +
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
  EXPECT_THAT(relations, ::testing::Contains(nlohmann::json({"onTable", 1})));
  EXPECT_THAT(relations, ::testing::Contains(nlohmann::json({"onTable", 2})));
  EXPECT_THAT(relations, ::testing::Not(::testing::Contains(nlohmann::json({"on", 1, 2}))));
}

TEST_F(Perceive, TheTextSaysWhatWasFoundAndTheAnnotatedImageIsWritten) {
  std::vector<std::string> args = pair();
  args.push_back("--annotate");
  args.push_back((dir_ / "seen.png").string());
  ASSERT_EQ(perceive(args), 0) << err_;
  EXPECT_THAT(out_, HasSubstr("segments: 2"));
  EXPECT_THAT(out_, HasSubstr("onTable(1)"));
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

TEST_F(Perceive, AWrongCommandLineIsAUsageError) {
  EXPECT_EQ(perceive({}), 2);
  EXPECT_THAT(err_, HasSubstr("needs a cloud"));
  EXPECT_EQ(perceive({"--depth", "d.png"}), 2);  // --color missing
  std::vector<std::string> args = pair();
  args.insert(args.end(), {"--clustering", "magic"});
  EXPECT_EQ(perceive(args), 2);
}

TEST_F(Perceive, OnARealCaptureOfABoxOnABoxTheUpperIsOnTheLower) {
  std::filesystem::path data = std::filesystem::path(SCENEKB_SOURCE_DIR) / ".." / "shared" / "data";
  if (const char* env = std::getenv("SCENEKB_DATA"); env != nullptr && *env != '\0') data = env;
  const auto cloud = data / "mOSD" / "test" / "test18.pcd";
  if (!std::filesystem::exists(cloud)) GTEST_SKIP() << cloud << " not found (see SCENEKB_DATA)";
  ASSERT_EQ(perceive({cloud.string(), "--json"}), 0) << err_;
  const nlohmann::json doc = nlohmann::json::parse(out_);
  ASSERT_EQ(doc["segments"].size(), 2U);
  // Segment ids go left to right in the image; in test18 the upper box's centre is left.
  EXPECT_EQ(doc["relations"], nlohmann::json::parse(R"([["on", 1, 2], ["onTable", 2]])"));
}

}  // namespace
}  // namespace scenekb::cli
