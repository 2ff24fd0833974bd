// A program outside the scenekb tree, built against the installed perception component:
// it renders a cube on a table and segments it.
#include <iostream>
#include <memory>

#include "scenekb/perception/mesh.h"
#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/synthetic_camera.h"

int main() {
  namespace sp = scenekb::perception;
  sp::TabletopScene scene;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 0.025);
  scene.objects.push_back(
      {1,
       std::make_shared<const sp::TriangleMesh>(sp::make_box({0.05, 0.05, 0.05})),
       pose,
       {200, 30, 30}});
  sp::SyntheticCamera camera;
  sp::RenderedFrame frame;
  camera.render(scene, sp::Head{}.camera_pose(), frame);
  const sp::Segmentation s = sp::segment_tabletop(frame.frame);
  std::cout << "segments " << s.segments.size() << "\n";
  return s.table && s.segments.size() == 1 ? 0 : 1;
}
