// Scoring detections by their image boxes: the right label and enough overlap make a true
// positive, each object counts once, and a mesh's projected box is where the camera sees it.
#include <gtest/gtest.h>

#include "eval/detection_score.h"

namespace scenekb::perception {
namespace {

TEST(IntersectionOverUnion, IsOneForTheSameBoxAndZeroForDisjointOnes) {
  EXPECT_DOUBLE_EQ(intersection_over_union({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(intersection_over_union({0, 0, 10, 10}, {20, 0, 10, 10}), 0.0);
  // Half of one inside the other: 50 / (100 + 100 - 50).
  EXPECT_DOUBLE_EQ(intersection_over_union({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(intersection_over_union({0, 0, 0, 0}, {0, 0, 0, 0}), 0.0);
}

TEST(ScoreDetections, TheRightLabelWithEnoughOverlapIsATruePositive) {
  const std::vector<LabelledBox> truth{{"duck", {100, 100, 50, 40}, 0},
                                       {"cat", {300, 200, 60, 80}, 0}};
  const DetectionScore s = score_detections({{"duck", {105, 102, 50, 40}, 0.9},   // right
                                             {"duck", {300, 200, 60, 80}, 0.95},  // wrong label
                                             {"cat", {0, 0, 20, 20}, 0.8}},       // wrong place
                                            truth);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_EQ(s.false_positives, 2);
  EXPECT_EQ(s.missed, 1);
  EXPECT_EQ(s.found, (std::vector<bool>{true, false}));
  EXPECT_DOUBLE_EQ(s.precision(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
}

TEST(ScoreDetections, ASecondDetectionOfOneObjectIsAFalsePositive) {
  const std::vector<LabelledBox> truth{{"ape", {10, 10, 40, 40}, 0}};
  const DetectionScore s =
      score_detections({{"ape", {12, 10, 40, 40}, 0.7}, {"ape", {10, 11, 40, 40}, 0.9}}, truth);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_EQ(s.false_positives, 1);
  EXPECT_EQ(s.missed, 0);
}

TEST(ScoreDetections, NothingDetectedHasPerfectPrecisionAndNoRecall) {
  const DetectionScore s = score_detections({}, {{"ape", {10, 10, 40, 40}, 0}});
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.recall(), 0.0);
}

TEST(ProjectedBox, ACubeOnTheOpticalAxisProjectsAroundThePrincipalPoint) {
  const TriangleMesh cube = make_box({0.1, 0.1, 0.1});
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 1.0);
  const Intrinsics k;
  const ImageBox b = projected_box(cube, pose, k);
  // The near face (z = 0.95) is the widest: 0.1 / 0.95 * 525 pixels.
  EXPECT_NEAR(b.width, 0.1 / 0.95 * 525, 1e-6);
  EXPECT_NEAR(b.x + b.width / 2, k.cx, 1e-6);
  EXPECT_NEAR(b.y + b.height / 2, k.cy, 1e-6);
}

}  // namespace
}  // namespace scenekb::perception
