// Oriented boxes and the field of view, against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "scenekb/kb/geometry.h"
#include "scenekb/kb/observations.h"

namespace scenekb::kb {
namespace {

OrientedBox cube(double x, double y, double z, double side = 0.05, double yaw_deg = 0) {
  OrientedBox b;
  b.centre = {x, y, z};
  b.orientation = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ());
  b.extents = {side, side, side};
  return b;
}

TEST(Geometry, AStackedCubesBottomMeetsTheTopOfTheOneBelow) {
  const OrientedBox lower = cube(0, 0, 0.025);
  const OrientedBox upper = cube(0, 0, 0.075);
  EXPECT_NEAR(top_z(lower), 0.05, 1e-12);
  EXPECT_NEAR(bottom_z(upper), 0.05, 1e-12);
  EXPECT_NEAR(footprint_overlap(upper, lower), 1.0, 1e-12);
}

TEST(Geometry, OverlapIsTheSharedAreaOverTheSmallerFootprint) {
  EXPECT_NEAR(footprint_overlap(cube(0, 0, 0), cube(0.025, 0, 0)), 0.5, 1e-12);
  EXPECT_NEAR(footprint_overlap(cube(0, 0, 0), cube(0.025, 0.025, 0)), 0.25, 1e-12);
  EXPECT_EQ(footprint_overlap(cube(0, 0, 0), cube(0.06, 0, 0)), 0.0);
  // A square and the same square turned 45 degrees share an octagon: 2 (sqrt 2 - 1) of it.
  EXPECT_NEAR(footprint_overlap(cube(0, 0, 0), cube(0, 0, 0, 0.05, 45)), 2 * (std::sqrt(2.0) - 1),
              1e-9);
  // A small cube wholly under a big one: all of the smaller.
  EXPECT_NEAR(footprint_overlap(cube(0, 0, 0, 0.2), cube(0.05, 0, 0)), 1.0, 1e-12);
}

TEST(Geometry, ABridgeOverTwoSupportsOverlapsBoth) {
  OrientedBox bridge;
  bridge.centre = {0, 0, 0.06};
  bridge.extents = {0.15, 0.05, 0.02};
  EXPECT_NEAR(footprint_overlap(bridge, cube(-0.05, 0, 0.025)), 1.0, 1e-12);
  EXPECT_NEAR(footprint_overlap(bridge, cube(0.05, 0, 0.025)), 1.0, 1e-12);
  EXPECT_NEAR(bottom_z(bridge), 0.05, 1e-12);
}

TEST(Geometry, TheGapIsTheDistanceBetweenFootprints) {
  EXPECT_NEAR(footprint_gap(cube(0, 0, 0), cube(0.07, 0, 0)), 0.02, 1e-12);
  EXPECT_EQ(footprint_gap(cube(0, 0, 0), cube(0.03, 0, 0)), 0.0);
  // Corner to corner along the diagonal.
  EXPECT_NEAR(footprint_gap(cube(0, 0, 0), cube(0.06, 0.06, 0)), std::sqrt(2.0) * 0.01, 1e-12);
  // A cube turned 45 degrees points a corner at the other: sqrt(2) * 0.025 from its centre.
  EXPECT_NEAR(footprint_gap(cube(0, 0, 0), cube(0.1, 0, 0, 0.05, 45)),
              0.1 - 0.025 - std::sqrt(2.0) * 0.025, 1e-12);
}

TEST(Geometry, ABoxLyingOnItsSideHasItsExtentsTurned) {
  OrientedBox b;
  b.centre = {0, 0, 0.025};
  b.orientation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  b.extents = {0.1, 0.05, 0.02};  // its y (0.05) now points up
  EXPECT_NEAR(bottom_z(b), 0.0, 1e-12);
  EXPECT_NEAR(top_z(b), 0.05, 1e-12);
  EXPECT_TRUE(contains(b, {0.04, 0.009, 0.045}));
  EXPECT_FALSE(contains(b, {0.04, 0.011, 0.025}));  // beyond its now-horizontal 2 cm
}

FieldOfView camera_looking_at_the_table() {
  // At (0, -0.6, 0.5), looking at the origin: +z towards it, x to the right (world x).
  FieldOfView v;
  v.position = {0, -0.6, 0.5};
  const Eigen::Vector3d z = (Eigen::Vector3d::Zero() - v.position).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  v.orientation = Eigen::Quaterniond(r);
  return v;
}

TEST(Geometry, AViewContainsWhatIsInFrontWithinItsAnglesAndDepths) {
  FieldOfView v = camera_looking_at_the_table();
  EXPECT_TRUE(in_view(v, {0, 0, 0}));
  EXPECT_TRUE(in_view(v, {0.3, 0, 0}));      // 0.3 m aside at 0.78 m: 21 degrees < 29
  EXPECT_FALSE(in_view(v, {0.6, 0, 0}));     // 38 degrees
  EXPECT_FALSE(in_view(v, {0, -0.9, 0.6}));  // behind the camera
  v.margin_deg = 10;                         // 29 - 10 = 19 degrees: 0.3 m aside is out
  EXPECT_FALSE(in_view(v, {0.3, 0, 0}));
  EXPECT_TRUE(in_view(v, {0.1, 0, 0}));
  v.far = 0.5;
  EXPECT_FALSE(in_view(v, {0, 0, 0}));  // 0.78 m away
}

TEST(CameraPose, MapsCameraCoordinatesToTheWorldAndNormalisesItsQuaternion) {
  CameraPose c;
  c.position = {1, 2, 3};
  c.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(c.world_from_camera().isApprox(
      Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));
  EXPECT_TRUE(
      (c.world_from_camera() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(1, 3, 3)));
  CameraPose scaled = c;
  scaled.orientation.coeffs() *= 2;  // off unit length: still the same rotation
  EXPECT_TRUE(scaled.world_from_camera().isApprox(c.world_from_camera()));
  EXPECT_NEAR(scaled.world_from_camera().linear().determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace scenekb::kb
