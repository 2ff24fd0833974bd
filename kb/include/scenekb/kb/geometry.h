// Geometry of oriented boxes on a table and of a camera's field of view: the pure functions
// behind the tabletop rules' built-ins (kb/builtins.h).
//
// Frames: the world (table) frame, metres, z up, the table top at z = 0. A box is its centre,
// its orientation and its full edge lengths; a camera looks along its own +z axis, x right,
// y down.
#pragma once

#include <Eigen/Geometry>

namespace scenekb::kb {

struct OrientedBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();  // full edge lengths, >= 0
};

/// The lowest and highest z of the box's corners.
double bottom_z(const OrientedBox& box);
double top_z(const OrientedBox& box);

/// The area of the intersection of the two boxes' footprints (their shadows on the table, a
/// convex polygon each), divided by the smaller footprint's area: 1 when one stands wholly
/// over the other, 0 when they do not overlap (or a footprint has no area).
double footprint_overlap(const OrientedBox& a, const OrientedBox& b);

/// The distance between the two footprints in the table plane: 0 when they touch or overlap.
double footprint_gap(const OrientedBox& a, const OrientedBox& b);

/// True if `point` is inside the box or on its surface.
bool contains(const OrientedBox& box, const Eigen::Vector3d& point);

/// A camera's field of view, as a frustum: the half-angles of the image, each reduced by
/// `margin_deg` (the paper's deliberately tighter field of view), between two depths.
struct FieldOfView {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // camera to world
  double horizontal_deg = 58.0;  // full angles: Kinect-like by default
  double vertical_deg = 45.0;
  double margin_deg = 0.0;
  double near = 0.3;
  double far = 4.0;
};

/// True if `point` is inside the frustum.
bool in_view(const FieldOfView& view, const Eigen::Vector3d& point);

/// `point` in the camera's frame: x right, y down, z along the view (metres).
Eigen::Vector3d in_camera_frame(const FieldOfView& view, const Eigen::Vector3d& point);

}  // namespace scenekb::kb
