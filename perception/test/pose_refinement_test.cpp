// ICP refinement of an object's pose against the depth: a pose a few centimetres and degrees
// off comes back to within millimetres, on a block alone and on a block standing on another;
// too little depth, or a pose nowhere near the object, leaves the pose as it was.
#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "scenekb/perception/pose_refinement.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

constexpr double kEdge = 0.05;

Eigen::Isometry3d camera_from_world(const kb::CameraPose& camera) {
  return camera.world_from_camera().inverse();
}

Eigen::Isometry3d block_at(const Eigen::Vector3d& where, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = where;
  pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return pose;
}

// The same pose moved by `offset` (camera frame) and turned by `degrees` about a tilted axis.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& pose, const Eigen::Vector3d& offset,
                            double degrees) {
  Eigen::Isometry3d p = pose;
  p.translation() += offset;
  p.linear() = Eigen::AngleAxisd(degrees * std::numbers::pi / 180,
                                 Eigen::Vector3d(0.3, 1.0, 0.2).normalized())
                   .toRotationMatrix() *
               p.linear();
  return p;
}

double angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180 / std::numbers::pi;
}

struct Scene {
  RenderedFrame frame;
  std::vector<Eigen::Isometry3d> camera_from_block;
};

Scene render(const std::vector<Eigen::Isometry3d>& blocks) {
  const auto mesh = std::make_shared<const TriangleMesh>(make_box({kEdge, kEdge, kEdge}));
  TabletopScene scene;
  for (std::size_t k = 0; k < blocks.size(); ++k)
    scene.objects.push_back({static_cast<int>(k) + 1, mesh, blocks[k], {200, 40, 40}});
  SyntheticCamera camera;
  Scene s;
  s.frame = camera.render(scene, Head{}.camera_pose());
  for (const Eigen::Isometry3d& b : blocks)
    s.camera_from_block.push_back(camera_from_world(s.frame.camera) * b);
  return s;
}

// The table top (world z = 0) in the camera frame, as refinement takes it.
RefinementOptions on_the_table(const kb::CameraPose& camera) {
  const Eigen::Isometry3d c = camera_from_world(camera);
  const Eigen::Vector3d n = c.linear() * Eigen::Vector3d::UnitZ();
  RefinementOptions o;
  o.support_plane = Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(c.translation()));
  return o;
}

const TriangleMesh& block_mesh() {
  static const TriangleMesh kMesh = make_box({kEdge, kEdge, kEdge});
  return kMesh;
}

TEST(PoseRefinement, APoseCentimetresAndDegreesOffComesBackToWithinMillimetres) {
  const Scene s = render({block_at({0.02, 0.03, kEdge / 2}, 0.3)});
  const Eigen::Isometry3d truth = s.camera_from_block[0];
  const Eigen::Isometry3d start = perturbed(truth, {0.015, -0.01, 0.012}, 8.0);
  const RefinedPose r =
      refine_pose(s.frame.frame, block_mesh(), start, on_the_table(s.frame.camera));
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.camera_from_model.translation() - truth.translation()).norm(), 0.003);
  EXPECT_LT(angle_deg(r.camera_from_model, truth), 2.0);
  EXPECT_GT(r.coverage, 0.8);
  EXPECT_LT(r.rms, 0.004);
}

TEST(PoseRefinement, TheUpperBlockOfATowerIsRefinedAgainstItsOwnFaces) {
  // The lower block's faces continue the upper one's: ICP must not slide down onto them.
  const Scene s =
      render({block_at({0.0, 0.0, kEdge / 2}, 0.2), block_at({0.005, -0.004, 1.5 * kEdge}, 0.35)});
  const Eigen::Isometry3d truth = s.camera_from_block[1];
  const RefinedPose r =
      refine_pose(s.frame.frame, block_mesh(), perturbed(truth, {-0.01, 0.012, 0.01}, 6.0),
                  on_the_table(s.frame.camera));
  ASSERT_TRUE(r.converged);
  // 3 degrees turn a 5 cm block's corners by 1.3 mm: well inside the relations' 1 cm.
  EXPECT_LT((r.camera_from_model.translation() - truth.translation()).norm(), 0.003);
  EXPECT_LT(angle_deg(r.camera_from_model, truth), 3.0);
}

TEST(PoseRefinement, WithoutTheTablePlaneItStillComesWithinTheRelationsTolerance) {
  // The table's points beside the block pull its lower faces: worse, but within a
  // centimetre and a few degrees.
  const Scene s = render({block_at({0.02, 0.03, kEdge / 2}, 0.3)});
  const Eigen::Isometry3d truth = s.camera_from_block[0];
  const RefinedPose r =
      refine_pose(s.frame.frame, block_mesh(), perturbed(truth, {0.015, -0.01, 0.012}, 8.0));
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.camera_from_model.translation() - truth.translation()).norm(), 0.005);
  EXPECT_LT(angle_deg(r.camera_from_model, truth), 5.0);
}

TEST(PoseRefinement, AFrameWithoutDepthNearThePoseLeavesItAsItWas) {
  const Scene s = render({block_at({0.02, 0.03, kEdge / 2}, 0.3)});
  RgbdFrame empty = s.frame.frame;
  for (Eigen::Vector3f& p : empty.points) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  const Eigen::Isometry3d start = s.camera_from_block[0];
  const RefinedPose r = refine_pose(empty, block_mesh(), start);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.points, 0);
  EXPECT_TRUE(r.camera_from_model.isApprox(start));
}

TEST(PoseRefinement, APoseInMidAirAboveTheBlockIsNotPulledOntoIt) {
  // 20 cm above the block: no frame point within reach, so nothing to refine against.
  const Scene s = render({block_at({0.02, 0.03, kEdge / 2}, 0.3)});
  Eigen::Isometry3d start = s.camera_from_block[0];
  start.translation() += camera_from_world(s.frame.camera).linear() * Eigen::Vector3d(0, 0, 0.2);
  const RefinedPose r = refine_pose(s.frame.frame, block_mesh(), start);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.camera_from_model.isApprox(start));
}

TEST(PoseRefinement, OptionsOutOfRangeAndAnEmptyMeshAreRefused) {
  const Scene s = render({block_at({0.0, 0.0, kEdge / 2}, 0.0)});
  RefinementOptions bad;
  bad.correspondence_distances = {};
  EXPECT_THROW((void)refine_pose(s.frame.frame, block_mesh(), s.camera_from_block[0], bad),
               std::invalid_argument);
  bad = {};
  bad.sample_spacing = 0;
  EXPECT_THROW((void)refine_pose(s.frame.frame, block_mesh(), s.camera_from_block[0], bad),
               std::invalid_argument);
  EXPECT_THROW((void)refine_pose(s.frame.frame, TriangleMesh{}, s.camera_from_block[0]),
               std::invalid_argument);
  bad = {};
  bad.coarse_iterations = 0;
  EXPECT_THROW((void)refine_pose(s.frame.frame, block_mesh(), s.camera_from_block[0], bad),
               std::invalid_argument);
  TriangleMesh broken = block_mesh();
  broken.vertices[0].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW((void)refine_pose(s.frame.frame, broken, s.camera_from_block[0]),
               std::invalid_argument);
}

// At the default 4 mm spacing a 20 m box would be 300 million surface samples and its dense
// neighbour grid 15 billion cells: both grow coarser instead, and the fit just fails.
TEST(PoseRefinement, AMeshOfTensOfMetresIsSampledAndGriddedCoarselyNotExhaustively) {
  const Scene s = render({block_at({0.0, 0.0, kEdge / 2}, 0.0)});
  const RefinedPose r = refine_pose(s.frame.frame, make_box({20, 20, 20}), s.camera_from_block[0]);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.camera_from_model.isApprox(s.camera_from_block[0]));
}

}  // namespace
}  // namespace scenekb::perception
