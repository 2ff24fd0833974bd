// LINE-MOD and LINE-MOD&HS on rendered tabletops: a block is found where it is, HS tells
// a red block from a green one of the same shape, and trained templates survive a save and
// a load.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "block_models.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/linemod_source.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

using testing::cube;
using testing::quick_views;

class Linemod : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    recognizer = new LinemodRecognizer({cube("red", {200, 30, 30}), cube("green", {30, 180, 30})},
                                       quick_views());
  }
  static void TearDownTestSuite() {
    delete recognizer;
    recognizer = nullptr;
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

  static LinemodRecognizer* recognizer;
};

LinemodRecognizer* Linemod::recognizer = nullptr;

// A template as the saved file has it: its parts' sizes, levels and features, sorted.
std::vector<int> saved_template(const cv::FileNode& pyramid) {
  std::vector<int> key;
  for (const cv::FileNode& part : pyramid["templates"]) {
    std::vector<std::vector<int>> features;
    for (const cv::FileNode& f : part["features"])
      features.push_back({static_cast<int>(f[0]), static_cast<int>(f[1]), static_cast<int>(f[2])});
    std::sort(features.begin(), features.end());
    key.insert(key.end(),
               {static_cast<int>(part["width"]), static_cast<int>(part["height"]),
                static_cast<int>(part["pyramid_level"]), static_cast<int>(features.size())});
    for (const std::vector<int>& f : features) key.insert(key.end(), f.begin(), f.end());
  }
  return key;
}

TEST_F(Linemod, TrainingKeepsOneTemplateOfViewsThatLookAlike) {
  // 8 azimuths x 2 elevations x 2 distances per model: 64 views for the two. A view gives
  // no template when it has too few features (none has, here), or when an earlier view of
  // the model gave the same one: a cube seen from opposite sides can look the same.
  const auto path = std::filesystem::temp_directory_path() / "scenekb_linemod_distinct.yml";
  recognizer->save(path.string());
  cv::FileStorage file(path.string(), cv::FileStorage::READ);
  ASSERT_TRUE(file.isOpened());
  std::set<std::pair<std::string, std::vector<int>>> seen;
  int templates = 0;
  for (const cv::FileNode& c : file["classes"])
    for (const cv::FileNode& pyramid : c["template_pyramids"]) {
      ++templates;
      EXPECT_TRUE(
          seen.emplace(static_cast<std::string>(c["class_id"]), saved_template(pyramid)).second)
          << "template " << static_cast<int>(pyramid["template_id"]) << " of "
          << static_cast<std::string>(c["class_id"]) << " repeats an earlier one";
    }
  file.release();
  std::filesystem::remove(path);
  EXPECT_EQ(templates, recognizer->templates());
  // Some views repeat others (56 templates were trained when this was written), but most
  // do not: a key that missed a difference would drop more.
  EXPECT_LT(templates, 2 * 8 * 2 * 2);
  EXPECT_GE(templates, 2 * 8 * 2 * 2 * 3 / 4);
}

TEST_F(Linemod, ABlockAloneIsFoundWhereItIs) {
  const Eigen::Vector3d truth(0.02, 0.03, 0.025);
  const RenderedFrame f = red_cube_at(truth);
  const std::vector<Detection> found = recognizer->detect(f.frame, 0.85);
  ASSERT_FALSE(found.empty());
  const kb::Recognition r = to_recognition(*recognizer, found.front(), f.camera,
                                           std::string(LinemodSource::kPlainName), false);
  EXPECT_EQ(r.type, "cube");
  EXPECT_EQ(r.color, "unknown");  // LINE-MOD alone cannot tell
  EXPECT_LT((r.position - truth).norm(), 0.03) << r.position.transpose();
  EXPECT_GE(r.similarity, 0.85);
}

TEST_F(Linemod, ARegionAroundTheBlockFindsWhatTheWholeImageFinds) {
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.02, 0.03, 0.025));
  const std::vector<Detection> whole = recognizer->detect(f.frame, 0.85);
  ASSERT_FALSE(whole.empty());
  const Detection& best = whole.front();
  const std::vector<Detection> around = recognizer->detect(
      f.frame, 0.85, ImageRegion{best.x - 16, best.y - 16, best.width + 32, best.height + 32});
  // The region (32 px beyond the asked one, on the pyramid's grid) holds the block well
  // inside it: the same match, to the pixel and the percent.
  const auto same = std::find_if(around.begin(), around.end(), [&](const Detection& d) {
    return d.model == best.model && d.template_id == best.template_id && d.x == best.x &&
           d.y == best.y;
  });
  ASSERT_NE(same, around.end());
  EXPECT_DOUBLE_EQ(same->similarity, best.similarity);
  // Outside the image, or of no area, is nothing to search.
  EXPECT_TRUE(recognizer->detect(f.frame, 0.85, ImageRegion{700, 10, 50, 50}).empty());
  EXPECT_TRUE(recognizer->detect(f.frame, 0.85, ImageRegion{10, 10, 0, 0}).empty());
}

// OpenCV's matching has size and alignment needs of its own (linemod_region.h, whose test
// tries many image sizes and pyramids): regions of every position and size on a real frame,
// huge and negative ones included, are searched without a crash, and each detection lies
// in the image.
TEST_F(Linemod, RegionsOfAnySizeAndPlaceAreSearchedSafely) {
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.02, 0.03, 0.025));
  std::mt19937 random(3);
  for (int k = 0; k < 40; ++k) {
    const int x = static_cast<int>(random() % 800) - 80, y = static_cast<int>(random() % 600) - 60;
    const int w = static_cast<int>(random() % 700), h = static_cast<int>(random() % 560);
    for (const Detection& d : recognizer->detect(f.frame, 0.85, ImageRegion{x, y, w, h})) {
      EXPECT_GE(d.x, 0);
      EXPECT_GE(d.y, 0);
      EXPECT_LE(d.x + d.width, f.frame.width);
      EXPECT_LE(d.y + d.height, f.frame.height);
    }
  }
  const int huge = std::numeric_limits<int>::max();
  EXPECT_TRUE(recognizer->detect(f.frame, 0.85, ImageRegion{huge, huge, huge, huge}).empty());
  // From far off the image's top-left to far past its bottom-right: the whole image.
  EXPECT_EQ(recognizer->detect(f.frame, 0.85, ImageRegion{-huge / 2, -huge / 2, huge, huge}).size(),
            recognizer->detect(f.frame, 0.85).size());
}

TEST_F(Linemod, HueAndSaturationTellARedBlockFromAGreenOne) {
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.02, 0.03, 0.025));
  const std::vector<Detection> found = recognizer->detect_with_hs(f.frame, 0.85);
  ASSERT_FALSE(found.empty());
  for (const Detection& d : found) {
    EXPECT_EQ(d.model, "cube_red");
    ASSERT_TRUE(d.hs_agreement.has_value());
  }
  EXPECT_EQ(to_recognition(*recognizer, found.front(), f.camera,
                           std::string(LinemodSource::kHsName), true)
                .color,
            "red");
}

TEST_F(Linemod, AThresholdOutsideZeroToOneIsRefused) {
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.02, 0.03, 0.025));
  for (double bad : {-0.1, 1.5, std::nan("")})
    EXPECT_THAT([&] { (void)recognizer->detect(f.frame, bad); },
                ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("threshold")))
        << bad;
}

// A caller's boxes reaching past the image, or past int's range, are clipped (no overflow:
// the ASan+UBSan build runs this); one with no pixel in the image is not accepted.
TEST_F(Linemod, TheHsTestClipsACallersBoxesToTheImage) {
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.02, 0.03, 0.025));
  const std::vector<Detection> found = recognizer->detect(f.frame, 0.85);
  ASSERT_FALSE(found.empty());
  const Detection& red = found.front();
  ASSERT_EQ(red.model, "cube_red");
  const int big = std::numeric_limits<int>::max();
  Detection reaching = red, outside = red, huge = red;
  reaching.width = big;  // from the block to the image's right edge
  outside.x = big - 1;
  huge.x = -big;
  huge.y = -big;
  huge.width = huge.height = big;  // ends before the image
  const std::vector<Detection> accepted =
      recognizer->accept_by_hs(f.frame, {red, reaching, outside, huge});
  ASSERT_FALSE(accepted.empty());
  EXPECT_EQ(accepted.front().x, red.x);
  for (const Detection& d : accepted) {
    EXPECT_NE(d.x, outside.x);
    EXPECT_NE(d.x, huge.x);
  }
}

TEST_F(Linemod, SavedTemplatesLoadAndFindTheSame) {
  const auto path = std::filesystem::temp_directory_path() / "scenekb_linemod_test.yml.gz";
  recognizer->save(path.string());
  const LinemodRecognizer loaded = LinemodRecognizer::load(path.string(), recognizer->models());
  EXPECT_EQ(loaded.templates(), recognizer->templates());
  const RenderedFrame f = red_cube_at(Eigen::Vector3d(0.0, -0.02, 0.025), 0.7);
  const auto a = recognizer->detect_with_hs(f.frame, 0.85);
  const auto b = loaded.detect_with_hs(f.frame, 0.85);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].model, b[k].model);
    EXPECT_EQ(a[k].template_id, b[k].template_id);
    EXPECT_DOUBLE_EQ(a[k].similarity, b[k].similarity);
    EXPECT_TRUE(a[k].camera_from_model.isApprox(b[k].camera_from_model));
  }
  // A file without one of the models, or a model missing from the file, is refused.
  std::vector<ObjectModel> more = recognizer->models();
  more.push_back(cube("blue", {30, 30, 200}));
  EXPECT_THAT([&] { (void)LinemodRecognizer::load(path.string(), more); },
              ::testing::ThrowsMessage<PerceptionError>(::testing::HasSubstr("cube_blue")));
  EXPECT_THAT([&] { (void)LinemodRecognizer::load(path.string(), {cube("red", {})}); },
              ::testing::ThrowsMessage<PerceptionError>(::testing::HasSubstr("cube_green")));
  std::filesystem::remove(path);
  EXPECT_THROW((void)LinemodRecognizer::load("/nonexistent/t.yml", recognizer->models()),
               PerceptionError);
}

// A saved template file with one edit: what OpenCV would divide by or index with.
class DamagedTemplates : public Linemod {
 protected:
  // Loads the saved file with the text between `open` and `close` after the first `anchor`
  // replaced by `with`; returns the error, or "loaded".
  static std::string load_edited(const std::string& anchor, const std::string& open,
                                 const std::string& close, const std::string& with) {
    // One file per test: ctest runs the tests of this fixture side by side.
    const auto path =
        std::filesystem::temp_directory_path() /
        ("scenekb_damaged_templates_" +
         std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".yml");
    recognizer->save(path.string());
    std::stringstream text;
    text << std::ifstream(path).rdbuf();
    std::string s = text.str();
    const std::size_t a = s.find(anchor);
    const std::size_t from = a == std::string::npos ? a : s.find(open, a);
    const std::size_t to = from == std::string::npos ? from : s.find(close, from + open.size());
    if (to == std::string::npos) return "'" + anchor + "' is not in the file";
    s.replace(from + open.size(), to - from - open.size(), with);
    std::ofstream(path) << s;
    try {
      (void)LinemodRecognizer::load(path.string(), recognizer->models());
    } catch (const PerceptionError& e) {
      std::filesystem::remove(path);
      return e.what();
    }
    std::filesystem::remove(path);
    return "loaded";
  }
};

TEST_F(DamagedTemplates, AZeroSpreadIsRefusedNotDividedBy) {
  EXPECT_THAT(load_edited("T: [", "[", "]", " 0, 8 "),
              ::testing::HasSubstr("'T' must be within 1..16, not 0"));
}

TEST_F(DamagedTemplates, AFeatureLabelOutOfRangeIsRefusedNotIndexedWith) {
  // The first feature of the first template: [ x, y, label ].
  EXPECT_THAT(load_edited("features:", "- [", "]", " 1, 1, 100000 "),
              ::testing::HasSubstr("has a feature at (1, 1) of label 100000: labels are 0..7"));
}

TEST_F(DamagedTemplates, AFeatureOutsideItsTemplateIsRefusedNotReadOutOfBounds) {
  EXPECT_THAT(load_edited("features:", "- [", "]", " 100000, 1, 0 "),
              ::testing::HasSubstr("has a feature at (100000, 1) of label 0, outside its"));
}

TEST_F(DamagedTemplates, AViewPoseThatIsNotARigidMotionIsRefused) {
  // The first entry of the first view's rotation, 1 or less, made 2.
  EXPECT_THAT(load_edited("pose:", "data: [", ",", " 2."),
              ::testing::HasSubstr("a view's pose is not a rigid motion"));
}

TEST(LinemodModels, NoModelsOrTwoOfOneNameAreRefused) {
  EXPECT_THROW(LinemodRecognizer({}, quick_views()), std::invalid_argument);
  EXPECT_THROW(LinemodRecognizer({cube("red", {}), cube("red", {})}, quick_views()),
               std::invalid_argument);
  ObjectModel no_mesh = cube("red", {});
  no_mesh.mesh = nullptr;
  EXPECT_THROW(LinemodRecognizer({no_mesh}, quick_views()), std::invalid_argument);
}

TEST(LinemodModels, OptionsOutOfRangeAreRefusedByName) {
  auto refused = [](auto edit, const char* name) {
    RecognizerOptions o;
    edit(o);
    EXPECT_THAT([&] { (void)LinemodRecognizer({cube("red", {})}, quick_views(), {}, o); },
                ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr(name)));
    EXPECT_THAT([&] { (void)LinemodRecognizer::load("/nonexistent/t.yml", {cube("red", {})}, o); },
                ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr(name)));
  };
  refused([](RecognizerOptions& o) { o.hue_bins = 0; }, "hue_bins");
  refused([](RecognizerOptions& o) { o.saturation_bins = 257; }, "saturation_bins");
  refused([](RecognizerOptions& o) { o.min_hs_agreement = std::nan(""); }, "min_hs_agreement");
  refused([](RecognizerOptions& o) { o.suppression_iou = 1.5; }, "suppression_iou");
  refused([](RecognizerOptions& o) { o.suppression_iou = -0.1; }, "suppression_iou");
}

}  // namespace
}  // namespace scenekb::perception
