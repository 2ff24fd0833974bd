// Refining a recognised object's pose with the depth it stands in: ICP (point to plane,
// coarse to fine) between the frame's points near the object and the camera-facing surface
// of its mesh. A LINE-MOD
// template pose is only as good as the nearest trained view (views are tens of degrees and
// centimetres apart); the relations' tolerances are a centimetre, so the pose must come from
// the depth, not the template.
//
//     Detection d = recognizer.detect(frame, 0.95).front();
//     RefinedPose r = refine_pose(frame, *model.mesh, d.camera_from_model);
//     if (r.converged) d.camera_from_model = r.camera_from_model;
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/engine/option_problems.h"
#include "scenekb/perception/mesh.h"
#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

struct RefinementOptions {
  /// Frame points farther than this from the initial position, beyond the mesh's bounding
  /// radius, are not the object's.
  double search_margin = 0.03;
  /// ICP's correspondence distances, from coarse to fine: one ICP run per entry.
  std::vector<double> correspondence_distances{0.03, 0.015, 0.007};
  int iterations = 30;  // of the finest run
  /// The coarser runs stop after this many steps: they only bring the pose within the
  /// finest distance's reach. Iterated longer they jitter (the pairs at a face's edge come
  /// and go), and on the synthetic tests 30 steps gave the same pose as 10.
  int coarse_iterations = 10;
  /// Surface samples of the mesh, about this far apart.
  double sample_spacing = 0.004;
  /// Fewer frame points than this near the object, or pairs in an ICP step: no refinement.
  int min_points = 30;
  /// ICP uses at most this many of the frame points near the object, evenly spread (every
  /// k-th in the image's order). Six unknowns need far fewer; more cost time, not accuracy.
  /// The fit's figures below are measured on all of them.
  int max_points = 600;
  /// The plane the object stands on, in the camera frame (n . p + d = 0, as Table::plane),
  /// if known: frame points within support_margin of it are the table's, and left out. The
  /// table's points next to an object would otherwise pull its lower faces outwards.
  std::optional<Eigen::Vector4d> support_plane;
  double support_margin = 0.006;
  /// The refined pose may not move further than this from the initial one (metres), nor
  /// turn more than max_rotation_deg: a larger step means ICP slid onto something else.
  double max_translation = 0.05;
  double max_rotation_deg = 30.0;

  bool operator==(const RefinementOptions&) const = default;
  /// Every option out of range, by name (engine/option_problems.h).
  [[nodiscard]] engine::OptionProblems validate() const;
};

struct RefinedPose {
  /// The refined pose, or the initial one when `converged` is false.
  Eigen::Isometry3d camera_from_model = Eigen::Isometry3d::Identity();
  bool converged = false;
  /// After refinement: the share of the frame points near the object (all within reach, table
  /// and neighbours too) that lie within the finest correspondence distance of the mesh,
  /// and their RMS distance, metres; and the share of the mesh's camera-facing surface that
  /// has a frame point that close (low when the object is occluded, or not there).
  double inlier_share = 0;
  double rms = 0;
  double coverage = 0;
  int points = 0;  // frame points near the object (ICP uses at most max_points of them)
};

/// Refines `initial` (the model in the camera frame) against the frame's points.
/// @throws std::invalid_argument for an empty mesh; engine::InvalidOptions (an
/// invalid_argument) for options with a problem (validate()).
RefinedPose refine_pose(const RgbdFrame& frame, const TriangleMesh& mesh,
                        const Eigen::Isometry3d& initial, const RefinementOptions& options = {});

}  // namespace scenekb::perception
