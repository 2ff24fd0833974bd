// Reading a BOP scene: the LINEMOD-Occluded subset's cameras and poses put each model where
// the dataset's own boxes (scene_gt_info.json) say it is; a malformed file is refused with
// its name and, for bad JSON, the line and column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "eval/bop.h"
#include "eval/detection_score.h"
#include "mosd_test_support.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/mesh.h"

namespace scenekb::perception {
namespace {

namespace fs = std::filesystem;

TEST(BopScene, TheModelsProjectOntoTheDatasetsOwnBoxes) {
  const auto data = testing::shared_data();
  if (!data) GTEST_SKIP() << testing::kNoDataMessage;
  const fs::path root = *data / "bop_lmo";
  const BopScene scene = read_bop_scene((root / "test" / "000002").string());
  ASSERT_EQ(scene.images.size(), 4U);  // the subset's four frames
  std::ifstream info_file(root / "test" / "000002" / "scene_gt_info.json");
  const nlohmann::json info = nlohmann::json::parse(info_file);
  int compared = 0;
  for (const int id : {1, 6, 9}) {
    const TriangleMesh mesh = load_ply(bop_model_path((root / "models").string(), id), 0.001);
    for (const BopImage& image : scene.images) {
      const nlohmann::json& boxes = info.at(std::to_string(image.image_id));
      for (std::size_t k = 0; k < image.objects.size(); ++k) {
        if (image.objects[k].object_id != id) continue;
        const ImageBox b =
            projected_box(mesh, image.objects[k].camera_from_model, image.intrinsics);
        const std::vector<double> expected = boxes.at(k).at("bbox_obj").get<std::vector<double>>();
        // The dataset's boxes are whole pixels.
        EXPECT_NEAR(b.x, expected[0], 1.5) << "object " << id << " image " << image.image_id;
        EXPECT_NEAR(b.y, expected[1], 1.5);
        EXPECT_NEAR(b.width, expected[2], 2.5);
        EXPECT_NEAR(b.height, expected[3], 2.5);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 12);
}

class BopFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("scenekb_bop_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_ / "rgb");
    std::ofstream(dir_ / "rgb" / "000003.png") << "not read by read_bop_scene";
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string error() {
    try {
      (void)read_bop_scene(dir_.string());
    } catch (const PerceptionError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

constexpr const char* kCamera = R"({"3": {"cam_K": [572.4, 0, 325.3, 0, 573.6, 242.0, 0, 0, 1]}})";

TEST_F(BopFiles, AGoodSceneGivesItsPosesInMetres) {
  write("scene_camera.json", kCamera);
  write(
      "scene_gt.json",
      R"({"3": [{"obj_id": 9, "cam_R_m2c": [1,0,0, 0,1,0, 0,0,1], "cam_t_m2c": [10, 20, 1000]}]})");
  const BopScene scene = read_bop_scene(dir_.string());
  ASSERT_EQ(scene.images.size(), 1U);
  EXPECT_EQ(scene.images[0].image_id, 3);
  EXPECT_DOUBLE_EQ(scene.images[0].intrinsics.fx, 572.4);
  ASSERT_EQ(scene.images[0].objects.size(), 1U);
  EXPECT_TRUE(scene.images[0].objects[0].camera_from_model.translation().isApprox(
      Eigen::Vector3d(0.01, 0.02, 1.0)));
}

TEST_F(BopFiles, BadJsonIsReportedWithItsFileLineAndColumn) {
  write("scene_camera.json", "{\n  \"3\": {\"cam_K\": [1, 2,, 3]}\n}");
  write("scene_gt.json", "{}");
  EXPECT_THAT(error(), ::testing::AllOf(::testing::HasSubstr("scene_camera.json"),
                                        ::testing::HasSubstr("line 2, column")));
}

TEST_F(BopFiles, AMissingOrMistypedFieldIsNamed) {
  write("scene_camera.json", R"({"3": {"cam_K": [1, 2, 3]}})");
  write("scene_gt.json", "{}");
  EXPECT_THAT(error(), ::testing::HasSubstr("'cam_K' must be an array of 9 numbers"));
  write("scene_camera.json", kCamera);
  write("scene_gt.json", R"({"3": [{"obj_id": "nine"}]})");
  EXPECT_THAT(error(), ::testing::HasSubstr("without an integer 'obj_id'"));
}

TEST_F(BopFiles, AnImageWithoutGroundTruthIsRefused) {
  write("scene_camera.json", kCamera);
  write("scene_gt.json", R"({"4": []})");
  EXPECT_THAT(error(), ::testing::AllOf(::testing::HasSubstr("scene_gt.json"),
                                        ::testing::HasSubstr("image 3")));
}

TEST_F(BopFiles, AMissingFileIsNamed) {
  EXPECT_THAT(error(), ::testing::HasSubstr("scene_camera.json: error: cannot read it"));
}

}  // namespace
}  // namespace scenekb::perception
