// Depth segmentation of a tabletop (PCL): the table plane by RANSAC, the points above it
// inside the table's outline, and clusters of them as kb::Segment observations.
//
//     perception::Segmentation s = perception::segment_tabletop(frame);
//     if (s.table) for (const auto& found : s.segments) model.observe({t, found.segment});
//
// Segments are expressed in the table frame that the fitted plane defines (z up, the table
// top at z = 0, kb/observations.h), so a rule file reads them as it reads any observation;
// `table->camera_pose` is where the camera is in that frame.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/engine/option_problems.h"
#include "scenekb/kb/observations.h"
#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

/// How points above the table are grouped into objects.
enum class Clustering {
  /// Euclidean clusters (PCL): objects that touch become one segment.
  kEuclidean,
  /// Euclidean clusters, each split where its surface is concave: supervoxels joined by
  /// locally convex connections (PCL's LCCP). Separates a box standing on a box.
  kConvex,
};

struct SegmenterOptions {
  // The table plane.
  double voxel_size = 0.02;        // spacing of the sample RANSAC sees in an organized cloud,
                                   // as seen from 2 m, metres
  double plane_threshold = 0.012;  // a point this close to the plane is on it
  int ransac_iterations = 1000;
  // Objects: points between these heights above the plane, inside its outline.
  double min_height = 0.008;
  double max_height = 0.5;
  // Clusters.
  Clustering clustering = Clustering::kConvex;
  double cluster_tolerance = 0.015;  // Euclidean neighbour distance, metres
  int min_points = 150;              // smaller clusters are noise
  /// Larger clusters are dropped. Not a bound a tabletop needs (a near object at a high
  /// resolution has hundreds of thousands of points): a caller's filter for walls and such.
  int max_points = std::numeric_limits<int>::max();
  // Supervoxels and convexity (Clustering::kConvex).
  double voxel_resolution = 0.008;
  double seed_resolution = 0.03;
  double concavity_tolerance_deg = 10.0;
  /// A convex part of at most this share of its cluster's supervoxels is merged into its
  /// largest neighbour; with two tilings, a piece of at most this share of its cluster's
  /// points where they disagree goes with its supervoxel.
  double min_segment_share = 0.05;
  /// Neighbouring supervoxels whose mean hues differ by more than this (degrees) are not
  /// grouped together by the convex split, when both have a hue: HSV saturation at least
  /// color_split_min_saturation and value at least 0.15. Two blocks stacked flush have no
  /// concave edge between them; of clearly different hues, they part. A block on a white,
  /// grey or dark one still merges with it. The parts of a cluster then give each hued
  /// point that is this far from its part's hue to a touching part of its own hue, if
  /// there is one: a supervoxel on the edge between two blocks went whole to one side.
  /// 0: hue is not used.
  double color_split_hue_deg = 40;
  double color_split_min_saturation = 0.25;
  /// How much a voxel's colour counts, against its position and normal, when supervoxels
  /// grow: above 0, a supervoxel keeps to one side of a colour edge on a flat face, so that
  /// the colour cut above has a boundary to cut at.
  double supervoxel_color_importance = 1;
  /// The convex split runs on a second tiling of supervoxels too (the first, refined once),
  /// and the two are reconciled: where they agree, their parts stand; where one joins two
  /// pieces that the other parts, the join stands unless the joining tiling has more
  /// parting edges (concave, or cut for colour) than joining ones between them. Where two
  /// objects' outlines cross, one supervoxel can straddle both and join them by one convex
  /// edge; the other tiling seldom places a supervoxel the same way. Costs a supervoxel
  /// refinement and a second LCCP run (docs/perception.md).
  bool second_tiling = true;
  // Boxes.
  double height_quantile = 0.02;  // a box spans its points' heights from this quantile to
                                  // 1 - it: stray points at an edge do not stretch it
  /// A segment whose low end lies within cluster_tolerance of the removed band (min_height)
  /// would have joined the table's points under the clustering's own rule: its box goes
  /// down to the plane, where its removed points were. Off: boxes start at their lowest kept
  /// point.
  bool complete_to_table = true;
  /// A box whose bottom floats above the table (the top face of a block seen over the one
  /// in front of it) goes down over the space the camera cannot see below it, to the first
  /// surface seen under it or to the table (needs an organized frame with intrinsics).
  bool complete_hidden_bottoms = true;
  /// Two segments that are the ends of one box, its middle hidden by an object lying across
  /// it (in line, of one height, a gap of 2.4 cm or more between them, something lying over
  /// the gap, nothing standing in it, and the camera not seeing the gap empty), become one
  /// segment (needs an organized frame with intrinsics; docs/perception.md).
  bool join_hidden_middles = true;

  bool operator==(const SegmenterOptions&) const = default;
  /// Every option out of range, by name (engine/option_problems.h).
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// The table the objects stand on.
struct Table {
  /// In the camera frame: n . p + d = 0, with n a unit vector pointing towards the camera.
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();
  /// Maps camera coordinates to table coordinates (z up from the plane, origin under the
  /// centre of the table's points, x along the camera's x projected on the plane).
  Eigen::Isometry3d table_from_camera = Eigen::Isometry3d::Identity();
  /// The camera in the table frame, with its field of view when the frame has intrinsics.
  kb::CameraPose camera_pose;
  /// Indices (into the frame's points) of the plane's inliers.
  std::vector<int> inliers;
};

struct FoundSegment {
  /// 1, 2, ... left to right in the image, by the centroid's x / z in bands of 0.02, and
  /// within a band top to bottom (y / z).
  int id = 0;
  /// The observation: an oriented box in the table frame, its point count and mean colour.
  kb::Segment segment;
  /// Mean of its points in the camera frame, metres.
  Eigen::Vector3d camera_centroid = Eigen::Vector3d::Zero();
  /// Indices into the frame's points.
  std::vector<int> indices;
};

struct Segmentation {
  std::optional<Table> table;  // none if no plane was found; then there are no segments
  std::vector<FoundSegment> segments;
};

/// Segments the frame. Deterministic: the same frame and options give the same result.
/// @throws std::invalid_argument for options out of range (named in the message), or
/// points and colours of different counts.
Segmentation segment_tabletop(const RgbdFrame& frame, const SegmenterOptions& options = {});

/// The table alone: what segment_tabletop() returns as `table`, without finding the objects
/// on it (a few milliseconds of the segmentation's tens). For a world frame on a frame
/// where the objects are not wanted. @throws as segment_tabletop().
std::optional<Table> fit_table(const RgbdFrame& frame, const SegmenterOptions& options = {});

}  // namespace scenekb::perception
