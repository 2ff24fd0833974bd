// The segment classifier: a segment's box, footprint fill and hue against the models' (the
// measures alone, then on rendered tables through the runner, after segmentation).
#include "scenekb/perception/segment_classifier.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "block_models.h"
#include "scenekb/perception/perception.h"
#include "scenekb/perception/segmentation_source.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

using testing::cube;

constexpr Rgb kRed{200, 30, 30}, kGreen{30, 170, 40}, kOrange{220, 120, 20};

ObjectModel cylinder(const std::string& color, Rgb rgb) {
  ObjectModel m;
  m.name = "cylinder_" + color;
  m.type = "cylinder";
  m.color = color;
  m.size = "medium";
  m.mesh = std::make_shared<const TriangleMesh>(make_cylinder(0.03, 0.06));
  m.rgb = rgb;
  m.extents = Eigen::Vector3d(0.06, 0.06, 0.06);
  return m;
}

// What a segment of exactly the model's measures would show.

std::vector<BlockShape> shapes(const std::vector<ObjectModel>& models) {
  std::vector<BlockShape> out;
  out.reserve(models.size());
  for (const ObjectModel& m : models) out.push_back(model_shape(m));
  return out;
}

TEST(SegmentClassifier, AModelsShapeIsItsBoxItsFootprintsFillAndItsHue) {
  EXPECT_NEAR(model_shape(cube("red", kRed)).fill, 1.0, 1e-6);
  EXPECT_NEAR(model_shape(cylinder("red", kRed)).fill, std::numbers::pi / 4, 0.01);
  const BlockShape red = model_shape(cube("red", kRed));
  EXPECT_NEAR(red.hsv.x(), 0.0, 1e-9);  // the hue of (200, 30, 30)
  EXPECT_EQ(red.footprint, Eigen::Vector2d(0.05, 0.05));
  EXPECT_DOUBLE_EQ(red.height, 0.05);
}

TEST(SegmentClassifier, ASegmentOfAModelsOwnMeasuresIsThatModel) {
  const std::vector<ObjectModel> models = {cube("red", kRed), cube("green", kGreen),
                                           cylinder("red", kRed)};
  const std::vector<BlockShape> s = shapes(models);
  const SegmentClassifierOptions options;
  for (std::size_t k = 0; k < models.size(); ++k) {
    EXPECT_DOUBLE_EQ(misfit((s[k]), s[k], options), 0.0);
    const std::optional<SegmentClass> named = classify((s[k]), s, models, options);
    ASSERT_TRUE(named.has_value()) << models[k].name;
    EXPECT_EQ(named->model, k);
  }
}

TEST(SegmentClassifier, TheMisfitIsTheWorstMeasureAsAFractionOfItsTolerance) {
  const BlockShape red = model_shape(cube("red", kRed));
  const SegmentClassifierOptions o;
  BlockShape taller = red;
  taller.height += o.height_tolerance_m / 2;
  EXPECT_NEAR(misfit(taller, red, o), 0.5, 1e-9);
  BlockShape longer = taller;  // the long side has twice the footprint's tolerance
  longer.footprint.x() += 1.5 * o.footprint_tolerance_m;
  EXPECT_NEAR(misfit(longer, red, o), 0.75, 1e-9);
  BlockShape orange = red;
  orange.hsv.x() = 360 - o.hue_tolerance_deg;  // the short way round the colour wheel
  EXPECT_NEAR(misfit(orange, red, o), 1.0, 1e-9);
  BlockShape grey = red;
  grey.hsv.y() = 0.1;  // no hue, against a model that has one
  EXPECT_EQ(misfit(grey, red, o), std::numeric_limits<double>::infinity());
}

TEST(SegmentClassifier, ASegmentThatFitsNoModelWithinTheTolerancesIsNamedByNone) {
  const std::vector<ObjectModel> models = {cube("red", kRed)};
  BlockShape big = model_shape(models[0]);
  big.height = 0.1;
  EXPECT_FALSE(classify(big, shapes(models), models, {}).has_value());
}

TEST(SegmentClassifier, ASegmentBetweenTwoModelsOfOtherColoursIsNamedByNeither) {
  const std::vector<ObjectModel> models = {cube("red", kRed), cube("orange", kOrange)};
  const std::vector<BlockShape> s = shapes(models);
  BlockShape between = s[0];
  between.hsv.x() = (s[0].hsv.x() + s[1].hsv.x()) / 2;  // red is 0, orange about 31 degrees
  ASSERT_LE(misfit(between, s[0], {}), 1.0);
  ASSERT_LE(misfit(between, s[1], {}), 1.0);
  EXPECT_FALSE(classify(between, s, models, {}).has_value());
  // Two models of the same attributes are no ambiguity: the nearer is named (the second
  // red, 3.5 degrees of hue away, is within the ambiguity of the first).
  std::vector<ObjectModel> twins = {cube("red", kRed), cube("red", Rgb{200, 40, 30})};
  twins[1].name = "cube_red_2";
  const std::vector<BlockShape> t = shapes(twins);
  const std::optional<SegmentClass> named = classify(t[0], t, twins, {});
  ASSERT_TRUE(named.has_value());
  EXPECT_EQ(named->model, 0U);
}

TEST(SegmentClassifier, OptionsOutOfRangeAreNamed) {
  SegmentClassifierOptions o;
  o.height_tolerance_m = 0;
  o.footprint_tolerance_m = -1;
  o.fill_tolerance = 2;
  o.hue_tolerance_deg = std::nan("");
  o.min_saturation = -0.1;
  o.ambiguity = 1.5;
  o.min_points = 0;
  o.similarity_floor = 1.1;
  o.explained_margin_m = -0.1;
  std::vector<std::string> named;
  for (const auto& p : o.validate()) named.push_back(p.field);
  EXPECT_THAT(named, ::testing::UnorderedElementsAre("height_tolerance_m", "footprint_tolerance_m",
                                                     "fill_tolerance", "hue_tolerance_deg",
                                                     "min_saturation", "ambiguity", "min_points",
                                                     "similarity_floor", "explained_margin_m"));
  EXPECT_THROW(SegmentClassifier({cube("red", kRed)}, o), std::invalid_argument);
  EXPECT_THROW(SegmentClassifier({}), std::invalid_argument);  // no models to name by
}

// --- On rendered tables, through the runner --------------------------------------------------

struct Placed {
  Eigen::Vector3d at;
  std::shared_ptr<const TriangleMesh> mesh;
  Rgb rgb;
};

// A source that says it recognised a model where the block at `at` stands, as LINE-MOD&HS
// would (its detections, under its name, for the sources after it).
class Recognized : public Source {
 public:
  explicit Recognized(Eigen::Vector3d at) : at_(std::move(at)) {}
  [[nodiscard]] std::string name() const override { return "linemod_hs"; }
  std::vector<kb::Observation> observe(FrameContext& context) override {
    Detection d;
    d.model = "cube_red";
    d.camera_from_model.translation() = context.world_from_camera().inverse() * at_;
    context.add_detections(name(), {d});
    return {};
  }

 private:
  Eigen::Vector3d at_;
};

std::vector<kb::Recognition> classified(const std::vector<Placed>& objects,
                                        const std::vector<ObjectModel>& models,
                                        std::unique_ptr<Source> before = nullptr) {
  TabletopScene scene;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = objects[k].at;
    scene.objects.push_back({static_cast<int>(k) + 1, objects[k].mesh, pose, objects[k].rgb});
  }
  const RenderedFrame f = SyntheticCamera().render(scene, Head{}.camera_pose());
  Perception perception;
  perception.add(std::make_unique<SegmentationSource>());
  if (before) perception.add(std::move(before));
  perception.add(std::make_unique<SegmentClassifier>(models));
  std::vector<kb::Recognition> out;
  for (const kb::Observation& o : perception.process(f.frame, f.camera, 0.0).observations)
    if (const auto* r = std::get_if<kb::Recognition>(&o.what)) out.push_back(*r);
  return out;
}

TEST(SegmentClassifier, TouchingBlocksOfARowAreEachNamedWhereTheyStand) {
  const std::vector<ObjectModel> models = {cube("red", kRed), cube("green", kGreen)};
  const auto mesh = models[0].mesh;
  const std::vector<Placed> row = {{{0.0, -0.05, 0.025}, mesh, kRed},
                                   {{0.0, 0.0, 0.025}, mesh, kGreen},
                                   {{0.0, 0.05, 0.025}, mesh, kRed}};
  const std::vector<kb::Recognition> named = classified(row, models);
  ASSERT_EQ(named.size(), row.size());
  for (const Placed& block : row) {
    const auto here = std::find_if(named.begin(), named.end(), [&](const kb::Recognition& r) {
      return (r.position - block.at).norm() < 0.01;
    });
    ASSERT_NE(here, named.end()) << "nothing named at " << block.at.transpose();
    EXPECT_EQ(here->color, block.rgb == kRed ? "red" : "green");
    EXPECT_EQ(here->type, "cube");
    EXPECT_EQ(here->source, SegmentClassifier::kName);
    EXPECT_GE(here->similarity, SegmentClassifierOptions{}.similarity_floor);
  }
}

TEST(SegmentClassifier, ACylinderIsNamedACylinderAndACubeOfItsColourACube) {
  const std::vector<ObjectModel> models = {cube("red", kRed), cylinder("red", kRed)};
  const std::vector<kb::Recognition> named = classified(
      {{{0.0, -0.1, 0.025}, models[0].mesh, kRed}, {{0.0, 0.1, 0.03}, models[1].mesh, kRed}},
      models);
  ASSERT_EQ(named.size(), 2U);
  for (const kb::Recognition& r : named)
    EXPECT_EQ(r.type, r.position.y() < 0 ? "cube" : "cylinder") << r.position.transpose();
}

TEST(SegmentClassifier, AnObjectNoModelFitsIsNotNamed) {
  const std::vector<ObjectModel> models = {cube("red", kRed)};
  const auto tall = std::make_shared<const TriangleMesh>(make_box({0.05, 0.05, 0.1}));
  EXPECT_TRUE(classified({{{0.0, 0.0, 0.05}, tall, kRed}}, models).empty());
  // Nor is a model-sized one of another colour.
  EXPECT_TRUE(classified({{{0.0, 0.0, 0.025}, models[0].mesh, kGreen}}, models).empty());
}

TEST(SegmentClassifier, ASegmentLineModHsRecognisedIsLeftToIt) {
  const std::vector<ObjectModel> models = {cube("red", kRed)};
  const std::vector<Placed> two = {{{0.0, -0.1, 0.025}, models[0].mesh, kRed},
                                   {{0.0, 0.1, 0.025}, models[0].mesh, kRed}};
  ASSERT_EQ(classified(two, models).size(), 2U);
  const std::vector<kb::Recognition> named =
      classified(two, models, std::make_unique<Recognized>(two[0].at));
  ASSERT_EQ(named.size(), 1U);
  EXPECT_NEAR(named[0].position.y(), 0.1, 0.01);  // only the block no detection explains
}

}  // namespace
}  // namespace scenekb::perception
