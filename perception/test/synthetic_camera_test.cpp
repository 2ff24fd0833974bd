// The synthetic camera: geometry that can be checked by hand, occlusion, the noise model,
// edge dropouts, illumination, determinism, and the head's pan and tilt.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

Eigen::Isometry3d at(double x, double y, double z, double yaw = 0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

// Straight down from 1 m above the table's centre: camera z is world -z.
kb::CameraPose looking_down(double height = 1.0) {
  Head head;
  head.position = Eigen::Vector3d(0, 0, height);
  head.tilt_deg = 90;
  return head.camera_pose();
}

RenderOptions noiseless() {
  RenderOptions o;
  o.noise_scale = 0;
  o.edge_dropout = 0;
  o.color_noise = 0;
  return o;
}

std::size_t centre_pixel(const Intrinsics& k) {
  return static_cast<std::size_t>(k.height / 2) * k.width + k.width / 2;
}

TEST(Head, AtZeroPanAndTiltTheCameraLooksAlongWorldXAndTiltingNinetyDegreesLooksDown) {
  Head head;
  head.tilt_deg = 0;
  const Eigen::Matrix3d r = head.camera_pose().orientation.toRotationMatrix();
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(r.col(1).isApprox(-Eigen::Vector3d::UnitZ()));  // image down is world down
  head.tilt_deg = 90;
  EXPECT_TRUE(
      head.camera_pose().orientation.toRotationMatrix().col(2).isApprox(-Eigen::Vector3d::UnitZ()));
  head.tilt_deg = 0;
  head.pan_deg = 90;  // to the left: world +y
  EXPECT_TRUE(
      head.camera_pose().orientation.toRotationMatrix().col(2).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(SyntheticCamera, LookingDownAtTheTableTheDepthAtTheCentreIsTheCamerasHeight) {
  SyntheticCamera camera({}, noiseless());
  const RenderedFrame f = camera.render(TabletopScene{}, looking_down(1.0));
  const std::size_t c = centre_pixel(camera.intrinsics());
  EXPECT_EQ(f.object_at[c], kTable);
  EXPECT_NEAR(f.frame.points[c].z(), 1.0, 1e-4);
  // Image rows run along world x (the table's 1.2 m), columns along y (its 0.8 m). At 1 m
  // the image covers 1.22 m across and 0.91 m down: the table fills it top to bottom, and
  // the middle row's ends see past the table's sides.
  const int w = camera.intrinsics().width;
  EXPECT_EQ(f.object_at[static_cast<std::size_t>(w) * 5 + w / 2], kTable);
  EXPECT_EQ(f.object_at[c - w / 2 + 5], 0);
  EXPECT_EQ(f.object_at[c + w / 2 - 5], 0);
}

TEST(SyntheticCamera, ABoxOnTheTableIsAsHighAsItIsAndHidesWhatIsBehindIt) {
  TabletopScene scene;
  scene.objects.push_back({7,
                           std::make_shared<const TriangleMesh>(make_box({0.1, 0.1, 0.2})),
                           at(0, 0, 0.1),
                           {255, 0, 0}});
  SyntheticCamera camera({}, noiseless());
  const RenderedFrame f = camera.render(scene, looking_down(1.0));
  const std::size_t c = centre_pixel(camera.intrinsics());
  EXPECT_EQ(f.object_at[c], 7);
  EXPECT_NEAR(f.frame.points[c].z(), 0.8, 1e-4);  // its top, 0.2 m above the table
  // 10 cm at 0.8 m is 525 * 0.1 / 0.8 = 66 pixels across.
  const long seen = std::count(f.object_at.begin(), f.object_at.end(), 7);
  EXPECT_NEAR(static_cast<double>(seen), 65.6 * 65.6, 200);
}

TEST(SyntheticCamera, AnObjectInFrontOccludesTheOneBehind) {
  const auto cube = std::make_shared<const TriangleMesh>(make_box({0.05, 0.05, 0.05}));
  TabletopScene scene;
  scene.objects.push_back({1, cube, at(0.3, 0, 0.025), {200, 0, 0}});
  TabletopScene both = scene;
  both.objects.push_back({2, cube, at(0.2, 0, 0.025), {0, 200, 0}});  // nearer the camera
  Head head;
  head.tilt_deg = 20;
  head.position = Eigen::Vector3d(-0.5, 0, 0.2);
  SyntheticCamera camera({}, noiseless());
  const RenderedFrame alone = camera.render(scene, head.camera_pose());
  const RenderedFrame hidden = camera.render(both, head.camera_pose());
  const auto count = [](const RenderedFrame& f, int id) {
    return std::count(f.object_at.begin(), f.object_at.end(), id);
  };
  ASSERT_GT(count(alone, 1), 100);
  EXPECT_GT(count(hidden, 2), 100);
  EXPECT_LT(count(hidden, 1), count(alone, 1) / 2);
}

TEST(SyntheticCamera, DepthNoiseGrowsWithDistanceAsTheKinectsDoes) {
  SyntheticCamera camera;
  auto spread_at = [&](double height) {
    const RenderedFrame f = camera.render(TabletopScene{}, looking_down(height));
    double sum = 0, sum2 = 0;
    long n = 0;
    for (std::size_t i = 0; i < f.true_depth.size(); ++i) {
      if (f.object_at[i] != kTable || !f.frame.points[i].allFinite()) continue;
      const double e = f.frame.points[i].z() - f.true_depth[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
    return std::sqrt(sum2 / n - (sum / n) * (sum / n));
  };
  // sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2: 0.0014 m at 0.7 m, 0.0042 m at 1.65 m.
  EXPECT_NEAR(spread_at(0.7), 0.0014, 0.0002);
  EXPECT_NEAR(spread_at(1.65), 0.0042, 0.0004);
}

TEST(SyntheticCamera, DepthGoesMissingAtObjectEdgesButNotInsideThem) {
  TabletopScene scene;
  scene.objects.push_back({1,
                           std::make_shared<const TriangleMesh>(make_box({0.1, 0.1, 0.1})),
                           at(0, 0, 0.05),
                           {200, 0, 0}});
  RenderOptions o;
  o.edge_dropout = 1.0;
  SyntheticCamera camera({}, o);
  const RenderedFrame f = camera.render(scene, looking_down(1.0));
  const std::size_t c = centre_pixel(camera.intrinsics());
  EXPECT_TRUE(f.frame.points[c].allFinite());
  long missing_on_box = 0;
  for (std::size_t i = 0; i < f.object_at.size(); ++i)
    if (f.object_at[i] == 1 && !f.frame.points[i].allFinite()) ++missing_on_box;
  // The outline of a 58 pixel square is about 4 x 58 pixels.
  EXPECT_GT(missing_on_box, 150);
  EXPECT_LT(missing_on_box, 600);
}

TEST(SyntheticCamera, DimmerIlluminationDarkensTheImage) {
  RenderOptions dim = noiseless();
  dim.illumination = 0.5;
  const RenderedFrame bright = SyntheticCamera({}, noiseless()).render({}, looking_down());
  const RenderedFrame dark = SyntheticCamera({}, dim).render({}, looking_down());
  const std::size_t c = centre_pixel(Intrinsics{});
  EXPECT_NEAR(dark.frame.colors[c][0], bright.frame.colors[c][0] / 2.0, 1.0);
}

TEST(SyntheticCamera, TheSameSeedGivesTheSameFrameAndAnotherSeedOtherNoise) {
  RenderOptions a, b;
  b.seed = 2;
  const RenderedFrame f1 = SyntheticCamera({}, a).render({}, looking_down());
  const RenderedFrame f2 = SyntheticCamera({}, a).render({}, looking_down());
  const RenderedFrame f3 = SyntheticCamera({}, b).render({}, looking_down());
  const std::size_t c = centre_pixel(Intrinsics{});
  EXPECT_EQ(f1.frame.points[c], f2.frame.points[c]);
  EXPECT_EQ(f1.frame.colors, f2.frame.colors);
  EXPECT_NE(f1.frame.colors, f3.frame.colors);
}

// An episode renders with one camera: each frame gets noise of its own by a new seed, the
// light changes by a new illumination, and a frame is what a fresh camera of those options
// renders.
TEST(SyntheticCamera, NewOptionsGiveTheNextFramesTheirNoiseAndLightWithTheSameCamera) {
  RenderOptions first, second;
  second.seed = 7;
  second.illumination = 0.6;
  SyntheticCamera camera({}, first);
  const RenderedFrame before = camera.render({}, looking_down());
  camera.set_options(second);
  const RenderedFrame after = camera.render({}, looking_down());
  EXPECT_EQ(camera.options().seed, 7U);
  EXPECT_NE(after.frame.colors, before.frame.colors);
  const RenderedFrame fresh = SyntheticCamera({}, second).render({}, looking_down());
  EXPECT_EQ(after.frame.colors, fresh.frame.colors);
  const std::size_t c = centre_pixel(Intrinsics{});
  EXPECT_EQ(after.frame.points[c], fresh.frame.points[c]);
  EXPECT_LT(after.frame.colors[c][0], before.frame.colors[c][0]);  // dimmer

  RenderOptions bad = second;
  bad.color_noise = -1;
  EXPECT_THROW(camera.set_options(bad), std::invalid_argument);
  EXPECT_EQ(camera.options().color_noise, second.color_noise);  // as they were
  SyntheticCamera moved = std::move(camera);
  // NOLINTNEXTLINE(bugprone-use-after-move): what a moved-from camera does is the test
  EXPECT_THROW(camera.set_options(second), std::logic_error);
  EXPECT_NO_THROW(moved.set_options(first));
}

TEST(SyntheticCamera, ABadSceneOrBadOptionsAreRefused) {
  TabletopScene scene;
  scene.objects.push_back({0, std::make_shared<const TriangleMesh>(make_box({1, 1, 1})), {}, {}});
  EXPECT_THROW((void)SyntheticCamera().render(scene, looking_down()), std::invalid_argument);
  scene.objects[0].id = 1;
  scene.objects[0].mesh = nullptr;
  EXPECT_THROW((void)SyntheticCamera().render(scene, looking_down()), std::invalid_argument);
  TriangleMesh broken = make_box({1, 1, 1});
  broken.triangles.emplace_back(0, 1, 99);
  scene.objects[0].mesh = std::make_shared<const TriangleMesh>(broken);
  EXPECT_THROW((void)SyntheticCamera().render(scene, looking_down()), std::invalid_argument);
  RenderOptions o;
  o.edge_dropout = 2;
  EXPECT_THROW(SyntheticCamera({}, o), std::invalid_argument);
  EXPECT_THROW((void)make_cylinder(0.1, 0.1, 2), std::invalid_argument);
  EXPECT_THROW((void)make_box({0.1, 0, 0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace scenekb::perception
