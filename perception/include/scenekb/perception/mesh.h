// Triangle meshes: what the synthetic camera draws and what LINE-MOD is trained from. Boxes
// and cylinders are made here; other shapes come from PLY files (through PCL's reader).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

/// In the model's own frame, metres. Triangles are counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // vertex indices
  /// One per vertex, or empty: the mesh then takes its object's colour.
  std::vector<Rgb> vertex_colors;
};

/// A box of the given full edge lengths, centred on the origin, faces along the axes.
TriangleMesh make_box(const Eigen::Vector3d& extents);

/// A cylinder of the given radius and height, its axis along z, centred on the origin, its
/// side made of `sides` flat faces (at least 3).
/// @throws std::invalid_argument for fewer sides or non-positive sizes.
TriangleMesh make_cylinder(double radius, double height, int sides = 32);

/// Reads a PLY mesh (vertices, faces, optional vertex colours), multiplying coordinates by
/// `scale` (0.001 for the BOP models, which are in millimetres). Faces of more than three
/// vertices are split into triangles.
/// @throws PerceptionError naming the file if it cannot be read, has no faces, has
/// coordinates that are not 32-bit floats, a face naming a vertex it does not have, or a
/// vertex that is not finite.
TriangleMesh load_ply(const std::string& path, double scale = 1.0);

/// The full edge lengths of the axis-aligned box around the vertices the triangles use (a
/// vertex no face uses does not count). Zero for a mesh without triangles.
Eigen::Vector3d extents_of(const TriangleMesh& mesh);

}  // namespace scenekb::perception
