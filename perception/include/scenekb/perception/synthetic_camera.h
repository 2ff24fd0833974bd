// A synthetic RGB-D camera over a tabletop: registered colour and depth images of meshes
// (boxes, cylinders, PLY models) in given poses, with a z-buffer, Lambertian shading, a
// Kinect-like depth noise that grows with distance, depth missing at object edges and an
// illumination factor; seeded and deterministic. Ground truth (the object at each pixel, the
// poses) comes with every frame. So construction episodes can be run and repeated, and
// recognisers trained from rendered views.
//
//     perception::TabletopScene scene;
//     scene.objects.push_back({1, perception::make_box({0.05, 0.05, 0.05}), pose, {200, 30, 30}});
//     perception::SyntheticCamera camera;
//     perception::RenderedFrame f = camera.render(scene, perception::Head{}.camera_pose());
//
// World frame: the table's (kb/observations.h): metres, z up, the table top at z = 0.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/kb/observations.h"
#include "scenekb/perception/mesh.h"
#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

struct SceneObject {
  int id = 0;  // > 0; what the ground-truth image holds at its pixels
  std::shared_ptr<const TriangleMesh> mesh;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model frame to world
  Rgb color{200, 200, 200};                                // for a mesh without vertex colours
};

struct TabletopScene {
  /// The table top: a slab whose top face is z = 0, centred under (x, y) = (0, 0).
  std::optional<Eigen::Vector2d> table_size = Eigen::Vector2d(1.2, 0.8);
  Rgb table_color{190, 160, 120};
  std::vector<SceneObject> objects;
};

/// A pan-tilt head: the camera at `position`, looking along world +x when pan and tilt are
/// 0; pan turns it to the left (about z), tilt down.
struct Head {
  Eigen::Vector3d position = Eigen::Vector3d(-0.7, 0.0, 0.6);
  double pan_deg = 0.0;
  double tilt_deg = 40.0;
  [[nodiscard]] kb::CameraPose camera_pose(const Intrinsics& intrinsics = {}) const;
};

struct RenderOptions {
  /// Depth noise: a normal error of sigma(z) = noise_scale * (0.0012 + 0.0019 (z - 0.4)^2)
  /// metres at depth z (Nguyen, Izadi and Lovell, 3DIMPVT 2012, for the Kinect); 0 for none.
  double noise_scale = 1.0;
  /// Depth is lost at a pixel whose 4-neighbour is farther by more than this (the shadow of
  /// an edge, where the projector's pattern is not seen) with this probability.
  double edge_jump = 0.03;
  double edge_dropout = 0.6;
  /// Brightness: 1 as trained; below darkens, above brightens (clipped at white).
  double illumination = 1.0;
  double ambient = 0.35;  // share of light that does not depend on the surface's angle
  Eigen::Vector3d light_direction = Eigen::Vector3d(0.3, 0.2, 1.0);  // towards the light
  /// Colour noise (standard deviation, in 0..255 levels).
  double color_noise = 2.0;
  std::uint64_t seed = 1;
};

/// Ground truth: kTable at the table's pixels, 0 where nothing is seen.
inline constexpr int kTable = -1;

struct RenderedFrame {
  RgbdFrame frame;             // camera frame, organized, with intrinsics
  std::vector<int> object_at;  // per pixel: the object's id, kTable or 0
  kb::CameraPose camera;       // where it was taken, in the world frame
  /// Depth before noise and dropouts (metres, 0 where nothing), for tests.
  std::vector<float> true_depth;
};

/// Not thread-safe: a camera keeps its drawing buffers from frame to frame (allocating 20 MB
/// a frame costs more than drawing it). One camera per thread.
class SyntheticCamera {
 public:
  explicit SyntheticCamera(Intrinsics intrinsics = {}, RenderOptions options = {});
  ~SyntheticCamera();
  /// A moved-from camera may only be destroyed or assigned to: render() throws
  /// std::logic_error.
  SyntheticCamera(SyntheticCamera&&) noexcept;
  SyntheticCamera& operator=(SyntheticCamera&&) noexcept;

  /// Renders the scene from `camera` (its orientation maps camera axes, x right, y down,
  /// z forward, to the world). The same scene, pose and options give the same frame.
  /// @throws std::invalid_argument for an object without a mesh, an id <= 0, or a mesh whose
  /// triangles name vertices it does not have.
  [[nodiscard]] RenderedFrame render(const TabletopScene& scene, const kb::CameraPose& camera);
  /// The same, into `out`, reusing its storage: what a loop over frames should call.
  void render(const TabletopScene& scene, const kb::CameraPose& camera, RenderedFrame& out);

  [[nodiscard]] const Intrinsics& intrinsics() const { return intrinsics_; }
  [[nodiscard]] const RenderOptions& options() const { return options_; }
  /// Options for the frames after this one, keeping the drawing buffers: an episode gives
  /// each frame its own noise (a seed of its own) and changes the light, with one camera.
  /// @throws std::invalid_argument for a value out of range (the options stay as they
  /// were), std::logic_error if moved from.
  void set_options(const RenderOptions& options);

 private:
  static void check(const RenderOptions& options);
  struct Buffers;
  Intrinsics intrinsics_;
  RenderOptions options_;
  std::unique_ptr<Buffers> buffers_;
};

}  // namespace scenekb::perception
