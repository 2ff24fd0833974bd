// Boxes completed over what the camera cannot see below them: the top face of a block seen
// over the one in front of it goes down to the table; the upper block of a stack stays on
// the one it rests on; with the option off, boxes keep to the points seen.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

SceneObject cube(int id, double x, double y, double z, Rgb color) {
  static const auto kMesh = std::make_shared<const TriangleMesh>(make_box({0.05, 0.05, 0.05}));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return {id, kMesh, pose, color};
}

// The segments' boxes, as the segmenter reports them.
std::vector<kb::Segment> boxes(const TabletopScene& scene, const SegmenterOptions& options) {
  SyntheticCamera camera;
  const RenderedFrame f = camera.render(scene, Head{}.camera_pose());
  const Segmentation s = segment_tabletop(f.frame, options);
  EXPECT_TRUE(s.table);
  std::vector<kb::Segment> out;
  out.reserve(s.segments.size());
  for (const FoundSegment& g : s.segments) out.push_back(g.segment);
  return out;
}

double bottom(const kb::Segment& s) { return s.centroid.z() - s.extents.z() / 2; }

// The segment of the blue block (hue about 225 degrees) or of the red one. (A frame
// segmented without the camera's pose has boxes in the fitted table's frame, not the
// scene's: colours tell the blocks apart.)
const kb::Segment& blue(const std::vector<kb::Segment>& segments, bool want_blue = true) {
  for (const kb::Segment& s : segments)
    if ((s.hsv.x() > 180 && s.hsv.x() < 270) == want_blue) return s;
  ADD_FAILURE() << "no segment of that colour";
  return segments.front();
}

TEST(HiddenBottoms, TheTopFaceOfABlockBehindAnotherGoesDownToTheTable) {
  TabletopScene scene;
  scene.objects.push_back(cube(1, -0.026, 0, 0.025, {200, 30, 30}));
  scene.objects.push_back(cube(2, 0.026, 0, 0.025, {30, 60, 200}));  // behind, as the camera sees
  const std::vector<kb::Segment> completed = boxes(scene, {});
  ASSERT_GE(completed.size(), 2U);
  EXPECT_LT(bottom(blue(completed)), 0.005);
  EXPECT_LT(bottom(blue(completed, false)), 0.005);
  SegmenterOptions off;
  off.complete_hidden_bottoms = false;
  const std::vector<kb::Segment> seen = boxes(scene, off);
  ASSERT_GE(seen.size(), 2U);
  EXPECT_GT(bottom(blue(seen)), 0.04);  // only its top face was seen
}

TEST(HiddenBottoms, TheUpperBlockOfAStackStaysOnTheOneBelow) {
  TabletopScene scene;
  scene.objects.push_back(cube(1, 0, 0, 0.025, {200, 30, 30}));
  scene.objects.push_back(cube(2, 0.003, -0.002, 0.075, {30, 60, 200}));
  const std::vector<kb::Segment> segments = boxes(scene, {});
  ASSERT_EQ(segments.size(), 2U);
  std::vector<double> bottoms = {bottom(segments[0]), bottom(segments[1])};
  std::sort(bottoms.begin(), bottoms.end());
  EXPECT_LT(bottoms[0], 0.005);
  EXPECT_GT(bottoms[1], 0.04);
  EXPECT_LT(bottoms[1], 0.06);
}

}  // namespace
}  // namespace scenekb::perception
