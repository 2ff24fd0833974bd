// The segmenter on small clouds built here (no data files): what it reports and what it
// refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "block_models.h"
#include "eval/segment_relations.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/pcd.h"
#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

// from, from + step, ... up to to (within rounding), counted in integers so that no float
// counter drifts.
std::vector<double> samples(double from, double to, double step) {
  const int n = static_cast<int>(std::floor((to - from) / step + 1e-9));
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) out.push_back(from + i * step);
  return out;
}

// A table (z = 1 m in front of the camera, facing it) of 60 x 60 cm sampled every 5 mm, and
// on it, towards the camera, a box of the given size centred at (x, y) on the table.
RgbdFrame table_with_box(double x, double y, double w, double d, double h) {
  RgbdFrame f;
  auto add = [&](float px, float py, float pz, Rgb c) {
    f.points.emplace_back(px, py, pz);
    f.colors.push_back(c);
  };
  for (double u : samples(-0.3, 0.3, 0.005))
    for (double v : samples(-0.3, 0.3, 0.005))
      if (std::abs(u - x) > w / 2 || std::abs(v - y) > d / 2)
        add(static_cast<float>(u), static_cast<float>(v), 1.0F, Rgb{200, 200, 200});
  // The box's top face (the camera looks along +z, so "up" from the table is -z).
  for (double u : samples(x - w / 2, x + w / 2, 0.004))
    for (double v : samples(y - d / 2, y + d / 2, 0.004))
      add(static_cast<float>(u), static_cast<float>(v), static_cast<float>(1.0 - h),
          Rgb{220, 30, 30});
  // Two side faces.
  for (double t : samples(0, h, 0.004)) {
    for (double u : samples(x - w / 2, x + w / 2, 0.004))
      add(static_cast<float>(u), static_cast<float>(y - d / 2), static_cast<float>(1.0 - t),
          Rgb{180, 20, 20});
    for (double v : samples(y - d / 2, y + d / 2, 0.004))
      add(static_cast<float>(x - w / 2), static_cast<float>(v), static_cast<float>(1.0 - t),
          Rgb{180, 20, 20});
  }
  f.width = static_cast<int>(f.points.size());
  f.height = 1;
  return f;
}

TEST(Segmentation, ABoxOnATableIsOneSegmentWithTheBoxsSizeRestingOnThePlane) {
  const Segmentation s = segment_tabletop(table_with_box(0.05, -0.02, 0.08, 0.06, 0.05));
  ASSERT_TRUE(s.table.has_value());
  ASSERT_EQ(s.segments.size(), 1U);
  const kb::Segment& box = s.segments[0].segment;
  // Sorted extents: the footprint's rectangle may be turned by 90 degrees.
  const double a = std::min(box.extents.x(), box.extents.y());
  const double b = std::max(box.extents.x(), box.extents.y());
  EXPECT_NEAR(a, 0.06, 0.01);
  EXPECT_NEAR(b, 0.08, 0.01);
  EXPECT_NEAR(box.extents.z(), 0.05, 0.006);
  EXPECT_NEAR(box.centroid.z() - box.extents.z() / 2, 0.0, 1e-9);  // completed to the table
  EXPECT_NEAR(s.segments[0].camera_centroid.x(), 0.05, 0.02);
  // Red: hue near 0 (or 360), saturated.
  EXPECT_TRUE(box.hsv.x() < 10 || box.hsv.x() > 350) << box.hsv.x();
  EXPECT_GT(box.hsv.y(), 0.7);
  // The table frame has z towards the camera: the camera is 1 m above the table.
  EXPECT_NEAR(s.table->camera_pose.position.z(), 1.0, 0.01);
}

// A supervoxel on the edge between two touching blocks goes whole to one of them; its points
// of the other's hue are given back, so each box is its block's (the colour split alone left
// the red ones 9 mm long and the green one 3 mm short).
TEST(Segmentation, TouchingBlocksOfDifferentHuesEachGetABoxOfTheirOwnSize) {
  const auto cube = std::make_shared<const TriangleMesh>(make_box({0.05, 0.05, 0.05}));
  TabletopScene scene;
  const Rgb red{200, 30, 30}, green{30, 170, 40};
  for (int k = -1; k <= 1; ++k) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.0, 0.05 * k, 0.025);
    scene.objects.push_back({k + 2, cube, pose, k == 0 ? green : red});
  }
  const RenderedFrame f = SyntheticCamera().render(scene, Head{}.camera_pose());
  const Segmentation s = segment_tabletop(f.frame);
  ASSERT_EQ(s.segments.size(), 3U);
  for (const FoundSegment& g : s.segments) {
    const Eigen::Vector3d& e = g.segment.extents;
    EXPECT_NEAR(std::max(e.x(), e.y()), 0.05, 0.006) << e.transpose();
    EXPECT_NEAR(std::min(e.x(), e.y()), 0.05, 0.006) << e.transpose();
  }
}

// Boxes rendered by the synthetic camera from the head's default pose.
RenderedFrame boxes(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& centre_size) {
  TabletopScene scene;
  int id = 1;
  const Rgb colours[] = {{200, 30, 30}, {30, 60, 200}, {30, 170, 40}};
  for (const auto& [centre, size] : centre_size) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = centre;
    scene.objects.push_back(
        {id, std::make_shared<const TriangleMesh>(make_box(size)), pose, colours[(id - 1) % 3]});
    ++id;
  }
  return SyntheticCamera().render(scene, Head{}.camera_pose());
}

double longest_side(const FoundSegment& f) {
  return std::max(f.segment.extents.x(), f.segment.extents.y());
}

// A wide flat box lying across a long one, overhanging its front by 5 cm: the long box's top
// is under it and its front face in its shadow, so the camera sees the long box's two ends
// apart. They are one segment again, 24 cm long (mOSD's test22 and test24 are such scenes).
TEST(Segmentation, TheTwoEndsOfABoxWhoseMiddleIsHiddenUnderAnotherAreOneSegment) {
  const RenderedFrame f =
      boxes({{{0.0, 0.0, 0.025}, {0.06, 0.24, 0.05}}, {{0.0, 0.0, 0.065}, {0.16, 0.08, 0.03}}});
  SegmenterOptions apart;
  apart.join_hidden_middles = false;
  ASSERT_EQ(segment_tabletop(f.frame, apart).segments.size(), 3U);  // the scene shows the split
  const Segmentation s = segment_tabletop(f.frame);
  ASSERT_EQ(s.segments.size(), 2U);
  const auto lower = std::min_element(s.segments.begin(), s.segments.end(), [](auto& a, auto& b) {
    return a.segment.centroid.z() < b.segment.centroid.z();
  });
  EXPECT_NEAR(longest_side(*lower), 0.24, 0.015);
  EXPECT_NEAR(lower->segment.extents.z(), 0.05, 0.008);
}

// Two boxes 4 cm apart with a plank across them (a bridge): the camera sees the table through
// the gap under the plank, so the boxes stay two.
TEST(Segmentation, TwoBoxesUnderABridgeWithTheGapSeenThroughStayTwo) {
  const RenderedFrame f = boxes({{{0.0, -0.07, 0.025}, {0.06, 0.10, 0.05}},
                                 {{0.0, 0.07, 0.025}, {0.06, 0.10, 0.05}},
                                 {{0.0, 0.0, 0.065}, {0.08, 0.16, 0.03}}});
  EXPECT_EQ(segment_tabletop(f.frame).segments.size(), 3U);
}

// Touching cubes in a row, a cube on the two middle ones: the pieces' boxes meet, and
// touching blocks are not the ends of one.
TEST(Segmentation, TouchingCubesUnderACubeRestingOnBothStaySeparate) {
  const RenderedFrame f = boxes({{{0.0, -0.0255, 0.025}, {0.05, 0.05, 0.05}},
                                 {{0.0, 0.0255, 0.025}, {0.05, 0.05, 0.05}},
                                 {{0.0, 0.0, 0.075}, {0.05, 0.05, 0.05}}});
  EXPECT_EQ(segment_tabletop(f.frame).segments.size(), 3U);
}

// A row of cubes going away from the camera, 3 cm apart: the farther ones show their tops
// over the nearer ones, their boxes floating until completed. A floating top between two
// cubes is a block standing between them, not an object lying across a hidden middle.
TEST(Segmentation, ARowGoingAwayFromTheCameraKeepsOneSegmentABlock) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> row;
  row.reserve(4);
  for (int k = 0; k < 4; ++k) row.push_back({{0.08 * k - 0.1, 0.0, 0.025}, {0.05, 0.05, 0.05}});
  EXPECT_EQ(segment_tabletop(boxes(row).frame).segments.size(), 4U);
  for (auto& [centre, size] : row) centre.x() = 0.0505 * (centre.x() + 0.1) / 0.08 - 0.1;
  EXPECT_EQ(segment_tabletop(boxes(row).frame).segments.size(), 4U);  // touching
}

constexpr double kEdge = 0.05;  // testing::cube's
constexpr Rgb kRed{200, 30, 30}, kGreen{30, 180, 30};

Eigen::Isometry3d yawed(const Eigen::Vector3d& where, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = where;
  pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return pose;
}

// Two 5 cm cubes, one flush on the other: their side faces are coplanar, so there is no
// concave edge between them for the convex split.
Segmentation flush_stack(Rgb lower, Rgb upper, const SegmenterOptions& options = {}) {
  TabletopScene scene;
  scene.objects.push_back(
      {1, testing::cube("a", lower).mesh, yawed({0.0, 0.0, kEdge / 2}, 0.3), lower});
  scene.objects.push_back(
      {2, testing::cube("b", upper).mesh, yawed({0.0, 0.0, 1.5 * kEdge}, 0.3), upper});
  const RenderedFrame f = SyntheticCamera().render(scene, Head{}.camera_pose());
  return segment_tabletop(f.frame, options);
}

TEST(FlushStack, TwoEqualCubesOfDifferentHuesArePartedByColorAndTheUpperIsOnTheLower) {
  const Segmentation s = flush_stack(kGreen, kRed);
  ASSERT_EQ(s.segments.size(), 2U);
  const auto by_height = [](const FoundSegment& a, const FoundSegment& b) {
    return a.segment.centroid.z() < b.segment.centroid.z();
  };
  const FoundSegment& lower = *std::min_element(s.segments.begin(), s.segments.end(), by_height);
  const FoundSegment& upper = *std::max_element(s.segments.begin(), s.segments.end(), by_height);
  EXPECT_NEAR(lower.segment.centroid.z(), kEdge / 2, 0.01);
  EXPECT_NEAR(upper.segment.centroid.z(), 1.5 * kEdge, 0.01);
  kb::WorldModel model(SCENEKB_TABLETOP_RULES);
  const std::vector<SegmentRelation> relations = relate_segments(s, model);
  EXPECT_THAT(relations, ::testing::Contains(SegmentRelation{"on", {upper.id, lower.id}}));
  EXPECT_THAT(relations, ::testing::Contains(SegmentRelation{"onTable", {lower.id}}));
  EXPECT_THAT(relations,
              ::testing::Not(::testing::Contains(SegmentRelation{"onTable", {upper.id}})));
}

// The limits of the colour cut, pinned down so that a change to them is noticed.
TEST(FlushStack, WithoutTheColorCutInOneColorOrOnAWhiteCubeTheCubesMakeOneSegment) {
  SegmenterOptions no_color;
  no_color.color_split_hue_deg = 0;
  EXPECT_EQ(flush_stack(kGreen, kRed, no_color).segments.size(), 1U);
  EXPECT_EQ(flush_stack(kRed, kRed).segments.size(), 1U);
  // White has no hue to differ by.
  EXPECT_EQ(flush_stack(Rgb{220, 220, 220}, kRed).segments.size(), 1U);
}

TEST(Segmentation, FitTableAloneFindsTheTableTheSegmenterDoes) {
  const RgbdFrame f = table_with_box(0.05, -0.02, 0.08, 0.06, 0.05);
  const Segmentation s = segment_tabletop(f);
  const std::optional<Table> t = fit_table(f);
  ASSERT_TRUE(s.table.has_value());
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->plane, s.table->plane);
  EXPECT_TRUE(t->table_from_camera.isApprox(s.table->table_from_camera, 0));
  EXPECT_EQ(t->camera_pose.position, s.table->camera_pose.position);
  EXPECT_EQ(t->inliers, s.table->inliers);
  // Without depth there is none; out-of-range options and a colour short are refused.
  RgbdFrame blind = f;
  for (Eigen::Vector3f& p : blind.points) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(fit_table(blind).has_value());
  SegmenterOptions o;
  o.plane_threshold = -1;
  EXPECT_THAT([&] { (void)fit_table(f, o); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                  ::testing::HasSubstr("plane_threshold")));
  RgbdFrame short_of_color = f;
  short_of_color.colors.pop_back();
  EXPECT_THAT([&] { (void)fit_table(short_of_color); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("fit_table")));
}

TEST(Segmentation, WithoutCompletionABoxStartsAtItsLowestKeptPoint) {
  SegmenterOptions options;
  options.complete_to_table = false;
  const Segmentation s = segment_tabletop(table_with_box(0, 0, 0.08, 0.06, 0.05), options);
  ASSERT_EQ(s.segments.size(), 1U);
  const kb::Segment& box = s.segments[0].segment;
  EXPECT_GT(box.centroid.z() - box.extents.z() / 2, options.min_height);
}

TEST(Segmentation, WithOneTilingABoxOnATableIsStillOneSegment) {
  SegmenterOptions options;
  options.second_tiling = false;
  const Segmentation s = segment_tabletop(table_with_box(0, 0, 0.08, 0.06, 0.05), options);
  ASSERT_EQ(s.segments.size(), 1U);
  EXPECT_GT(s.segments[0].indices.size(), 500U);
}

TEST(Segmentation, APointOnThePlaneFarBeyondAnySensorDoesNotHideTheTable) {
  // An inlier 1e30 m away once made PCL's plane refinement overflow: no table was found.
  RgbdFrame f = table_with_box(0, 0, 0.08, 0.06, 0.05);
  f.points.emplace_back(1e30F, 0.0F, 1.0F);
  f.colors.push_back(Rgb{200, 200, 200});
  f.width = static_cast<int>(f.points.size());
  const Segmentation s = segment_tabletop(f);
  ASSERT_TRUE(s.table.has_value());
  EXPECT_EQ(s.segments.size(), 1U);
  EXPECT_NEAR(s.table->camera_pose.position.z(), 1.0, 0.01);
}

TEST(Segmentation, AFrameWithoutDepthHasNoTableAndNoSegments) {
  RgbdFrame f;
  f.width = 64;
  f.height = 48;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.points.assign(std::size_t{64} * 48, Eigen::Vector3f(nan, nan, nan));
  f.colors.assign(std::size_t{64} * 48, Rgb{0, 0, 0});
  const Segmentation s = segment_tabletop(f);
  EXPECT_FALSE(s.table.has_value());
  EXPECT_TRUE(s.segments.empty());
  EXPECT_FALSE(segment_tabletop(RgbdFrame{}).table.has_value());
}

TEST(Segmentation, OptionsOutOfRangeAreRefusedByName) {
  SegmenterOptions o;
  o.voxel_size = 0;
  EXPECT_THAT([&] { (void)segment_tabletop(RgbdFrame{}, o); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("voxel_size")));
  o = {};
  o.seed_resolution = o.voxel_resolution;
  EXPECT_THAT(
      [&] { (void)segment_tabletop(RgbdFrame{}, o); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("seed_resolution")));
  o = {};
  o.color_split_hue_deg = 200;
  EXPECT_THAT(
      [&] { (void)segment_tabletop(RgbdFrame{}, o); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("color_split_hue_deg")));
  o = {};
  o.supervoxel_color_importance = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { (void)segment_tabletop(RgbdFrame{}, o); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("supervoxel_color_importance")));
}

TEST(Segmentation, PointsAndColorsOfDifferentCountsAreRefused) {
  RgbdFrame f = table_with_box(0, 0, 0.05, 0.05, 0.05);
  f.colors.pop_back();
  EXPECT_THROW((void)segment_tabletop(f), std::invalid_argument);
}

TEST(Pcd, AFileThatIsNotAPointCloudIsAnErrorNamingIt) {
  const auto path = std::filesystem::temp_directory_path() / "scenekb_not_a_cloud.pcd";
  std::ofstream(path) << "this is not a PCD file\n";
  EXPECT_THAT([&] { (void)read_pcd(path.string()); },
              ::testing::ThrowsMessage<PerceptionError>(::testing::HasSubstr(path.string())));
  std::filesystem::remove(path);
  EXPECT_THROW((void)read_pcd("/nonexistent/cloud.pcd"), PerceptionError);
}

TEST(Pcd, AnOrganizedKinectCloudGetsTheKinectsIntrinsics) {
  const auto path = std::filesystem::temp_directory_path() / "scenekb_small.pcd";
  {
    std::ofstream out(path);
    out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
           "WIDTH 320\nHEIGHT 240\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 76800\nDATA ascii\n";
    for (int i = 0; i < 320 * 240; ++i) out << "0 0 " << (i % 2 == 0 ? "1" : "0") << "\n";
  }
  const LabelledFrame f = read_pcd(path.string());
  std::filesystem::remove(path);
  ASSERT_TRUE(f.frame.intrinsics.has_value());
  EXPECT_DOUBLE_EQ(f.frame.intrinsics->fx, 262.5);
  EXPECT_TRUE(f.labels.empty());
  EXPECT_TRUE(f.frame.points[0].allFinite());
  EXPECT_FALSE(f.frame.points[1].allFinite());  // zero depth is no depth
}

TEST(RgbdFrame, ADepthImageBackProjectsThroughTheIntrinsics) {
  Intrinsics k;
  k.width = 4;
  k.height = 2;
  k.fx = k.fy = 2;
  k.cx = 1.5;
  k.cy = 0.5;
  std::vector<float> depth = {1, 2, 0, std::numeric_limits<float>::quiet_NaN(), 1, 1, 1, 1};
  const RgbdFrame f = frame_from_depth(k, depth, std::vector<Rgb>(8, Rgb{1, 2, 3}));
  EXPECT_TRUE(f.organized());
  EXPECT_FLOAT_EQ(f.points[0].x(), -0.75F);  // (0 - 1.5) * 1 / 2
  EXPECT_FLOAT_EQ(f.points[1].x(), -0.5F);   // (1 - 1.5) * 2 / 2
  EXPECT_FALSE(f.points[2].allFinite());
  EXPECT_FALSE(f.points[3].allFinite());
  EXPECT_THROW((void)frame_from_depth(k, depth, {}), std::invalid_argument);
}

}  // namespace
}  // namespace scenekb::perception
