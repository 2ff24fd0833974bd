// LINE-MOD and LINE-MOD&HS on rendered tabletops: a block is found where it is, HS tells
// a red block from a green one of the same shape, and trained templates survive a save and
// a load.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "scenekb/perception/errors.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

ObjectModel cube(const std::string& color, Rgb rgb) {
  ObjectModel m;
  m.name = "cube_" + color;
  m.type = "cube";
  m.color = color;
  m.size = "small";
  m.shape = "box";
  m.mesh = std::make_shared<const TriangleMesh>(make_box({0.05, 0.05, 0.05}));
  m.rgb = rgb;
  m.extents = Eigen::Vector3d(0.05, 0.05, 0.05);
  return m;
}

// Few views, so that training takes a second: the head's default view of the table's centre
// is at about 40 degrees of elevation and 0.93 m.
ViewSphere test_views() {
  ViewSphere v;
  v.azimuths = 8;
  v.elevations_deg = {35.0, 45.0};
  v.distances_m = {0.85, 1.0};
  return v;
}

class Linemod : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    recognizer_ = new LinemodRecognizer({cube("red", {200, 30, 30}), cube("green", {30, 180, 30})},
                                        test_views());
  }
  static void TearDownTestSuite() {
    delete recognizer_;
    recognizer_ = nullptr;
  }

  // One red cube on the table in front of the head, turned by `yaw`.
  static RenderedFrame red_cube_at(const Eigen::Vector3d& where, double yaw = 0.3) {
    TabletopScene scene;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = where;
    pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    scene.objects.push_back({1, cube("red", {}).mesh, pose, {200, 30, 30}});
    SyntheticCamera camera;
    return camera.render(scene, Head{}.camera_pose());
  }

  static LinemodRecognizer* recognizer_;
};

LinemodRecognizer* Linemod::recognizer_ = nullptr;

TEST_F(Linemod, TrainingRendersATemplateForEveryUsableView) {
  // 8 azimuths x 2 elevations x 2 distances per model; a view may give none (too few
  // features), none did here.
  EXPECT_EQ(recognizer_->templates(), 2 * 8 * 2 * 2);
}

TEST_F(Linemod, ABlockAloneIsFoundWhereItIs) {
  const Eigen::Vector3d truth(0.02, 0.03, 0.025);
  const RenderedFrame f = red_cube_at(truth);
  const std::vector<Detection> found = recognizer_->detect(f.frame, 0.85);
  ASSERT_FALSE(found.empty());
  const kb::Recognition r = recognizer_->to_recognition(found.front(), f.camera, "linemod");
  EXPECT_EQ(r.type, "cube");
  EXPECT_EQ(r.color, "unknown");  // LINE-MOD alone cannot tell
  EXPECT_LT((r.position - truth).norm(), 0.03) << r.position.transpose();
  EXPECT_GE(r.similarity, 0.85);
}

TEST_F(Linemod, HueAndSaturationTellARedBlockFromAGreenOne) {
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.02, 0.03, 0.025));
  const std::vector<Detection> found = recognizer_->detect_with_hs(f.frame, 0.85);
  ASSERT_FALSE(found.empty());
  for (const Detection& d : found) {
    EXPECT_EQ(d.model, "cube_red");
    ASSERT_TRUE(d.hs_agreement.has_value());
  }
  EXPECT_EQ(recognizer_->to_recognition(found.front(), f.camera, "linemod_hs").color, "red");
}

TEST_F(Linemod, SavedTemplatesLoadAndFindTheSame) {
  const auto path = std::filesystem::temp_directory_path() / "scenekb_linemod_test.yml.gz";
  recognizer_->save(path.string());
  const LinemodRecognizer loaded = LinemodRecognizer::load(path.string(), recognizer_->models());
  EXPECT_EQ(loaded.templates(), recognizer_->templates());
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.0, -0.02, 0.025), 0.7);
  const auto a = recognizer_->detect_with_hs(f.frame, 0.85);
  const auto b = loaded.detect_with_hs(f.frame, 0.85);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].model, b[k].model);
    EXPECT_EQ(a[k].template_id, b[k].template_id);
    EXPECT_DOUBLE_EQ(a[k].similarity, b[k].similarity);
    EXPECT_TRUE(a[k].camera_from_model.isApprox(b[k].camera_from_model));
  }
  // A file without one of the models, or a model missing from the file, is refused.
  std::vector<ObjectModel> more = recognizer_->models();
  more.push_back(cube("blue", {30, 30, 200}));
  EXPECT_THAT([&] { (void)LinemodRecognizer::load(path.string(), more); },
              ::testing::ThrowsMessage<PerceptionError>(::testing::HasSubstr("cube_blue")));
  EXPECT_THAT([&] { (void)LinemodRecognizer::load(path.string(), {cube("red", {})}); },
              ::testing::ThrowsMessage<PerceptionError>(::testing::HasSubstr("cube_green")));
  std::filesystem::remove(path);
  EXPECT_THROW((void)LinemodRecognizer::load("/nonexistent/t.yml", recognizer_->models()),
               PerceptionError);
}

TEST(LinemodModels, NoModelsOrTwoOfOneNameAreRefused) {
  EXPECT_THROW(LinemodRecognizer({}, test_views()), std::invalid_argument);
  EXPECT_THROW(LinemodRecognizer({cube("red", {}), cube("red", {})}, test_views()),
               std::invalid_argument);
  ObjectModel no_mesh = cube("red", {});
  no_mesh.mesh = nullptr;
  EXPECT_THROW(LinemodRecognizer({no_mesh}, test_views()), std::invalid_argument);
}

}  // namespace
}  // namespace scenekb::perception
