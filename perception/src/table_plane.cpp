#include "table_plane.h"

#include <algorithm>
#include <cmath>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "convex_outline.h"

namespace scenekb::perception::detail {

namespace {

// x along the camera's x as seen on the table (so that images and table maps agree), z the
// plane's normal, origin under the centre of the inliers.
Eigen::Isometry3d table_frame(const Eigen::Vector3d& normal, const Eigen::Vector3d& centre) {
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - normal * normal.x();
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - normal * normal.y();
  x.normalize();
  const Eigen::Vector3d y = normal.cross(x);
  Eigen::Matrix3d table_from_camera_rotation;
  table_from_camera_rotation.row(0) = x;
  table_from_camera_rotation.row(1) = y;
  table_from_camera_rotation.row(2) = normal;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = table_from_camera_rotation;
  t.translation() = -(table_from_camera_rotation * centre);
  return t;
}

// A point the table can be made of: finite, and within a kilometre of the frame's origin. A
// point on the table's plane 1e30 m away is an inlier, and PCL's refinement of the plane,
// in floats, squares its coordinates into infinities: no table was found.
constexpr float kFarthest = 1000.0F;

// (A NaN or an infinity makes the squared norm fail the comparison: that is the finiteness
// test too, in one comparison.)
bool usable(const Eigen::Vector3f& p) { return p.squaredNorm() < kFarthest * kFarthest; }

}  // namespace

std::optional<Table> find_table(const Cloud& cloud, const RgbdFrame& frame,
                                const SegmenterOptions& options) {
  // RANSAC sees a sparse sample of the usable points, taken evenly along the cloud: for an
  // organized cloud every stride^2-th, stride being the pixels a voxel of voxel_size spans
  // seen from 2 m (5 for the Kinect and 2 cm); for an unorganized one at most about
  // kMostUnorganizedSample. Every stride-th pixel of every stride-th row would be cheaper,
  // but a sensor's dead columns or rows can fall exactly on those and hide the table. (A
  // voxel grid costs more than the fit itself.)
  std::size_t finite = 0;
  for (const Point& p : cloud.points)
    if (usable(p.getVector3fMap())) ++finite;
  std::size_t every = 1;
  if (cloud.isOrganized() && frame.intrinsics) {
    const auto stride = static_cast<std::size_t>(
        std::max(1, static_cast<int>(options.voxel_size * frame.intrinsics->fx / 2.0)));
    every = stride * stride;
  } else {
    constexpr std::size_t kMostUnorganizedSample = 20000;
    every = std::max<std::size_t>(1, finite / kMostUnorganizedSample);
  }
  auto downsampled = std::make_shared<Cloud>();
  downsampled->reserve(finite / every + 1);
  std::size_t k = 0;
  for (const Point& p : cloud.points)
    if (usable(p.getVector3fMap()) && k++ % every == 0) downsampled->push_back(p);
  if (downsampled->size() < 3) return std::nullopt;

  pcl::SACSegmentation<Point> ransac;
  ransac.setOptimizeCoefficients(true);
  ransac.setModelType(pcl::SACMODEL_PLANE);
  ransac.setMethodType(pcl::SAC_RANSAC);
  ransac.setDistanceThreshold(options.plane_threshold);
  ransac.setMaxIterations(options.ransac_iterations);
  ransac.setInputCloud(downsampled);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  ransac.segment(inliers, coefficients);
  if (inliers.indices.size() < 3 || coefficients.values.size() != 4) return std::nullopt;

  Table table;
  Eigen::Vector4d plane(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                        coefficients.values[3]);
  plane /= plane.head<3>().norm();
  if (plane[3] < 0) plane = -plane;  // the camera (the origin) on the positive side
  table.plane = plane;

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const Eigen::Vector3f& p = frame.points[i];
    if (!usable(p)) continue;
    if (std::abs(height_above(table, p)) < options.plane_threshold) {
      table.inliers.push_back(static_cast<int>(i));
      sum += p.cast<double>();
    }
  }
  if (table.inliers.size() < 3) return std::nullopt;
  const Eigen::Vector3d normal = plane.head<3>();
  Eigen::Vector3d centre = sum / static_cast<double>(table.inliers.size());
  centre -= normal * (normal.dot(centre) + plane[3]);
  table.table_from_camera = table_frame(normal, centre);

  const Eigen::Isometry3d camera_in_table = table.table_from_camera;
  table.camera_pose.position = camera_in_table.translation();
  table.camera_pose.orientation = Eigen::Quaterniond(camera_in_table.linear()).normalized();
  if (frame.intrinsics) {
    table.camera_pose.horizontal_fov_deg = frame.intrinsics->horizontal_fov_deg();
    table.camera_pose.vertical_fov_deg = frame.intrinsics->vertical_fov_deg();
  }
  return table;
}

std::vector<int> points_above(const RgbdFrame& frame, const Table& table,
                              const SegmenterOptions& options) {
  // The outline from at most about 20 000 inliers: a hull does not need them all.
  // ConvexOutline builds their hull. (In floats, as the outline was first made.)
  const std::size_t step = std::max<std::size_t>(1, table.inliers.size() / 20000);
  std::vector<Eigen::Vector2d> hull;
  hull.reserve(table.inliers.size() / step + 1);
  for (std::size_t k = 0; k < table.inliers.size(); k += step) {
    const int i = table.inliers[k];
    const Eigen::Vector3d q = table.table_from_camera * frame.points[i].cast<double>();
    hull.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  }
  const ConvexOutline inside(std::move(hull));
  std::vector<int> above;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const Eigen::Vector3f& p = frame.points[i];
    if (!p.allFinite()) continue;
    const double h = height_above(table, p);
    if (h <= options.min_height || h > options.max_height) continue;
    const Eigen::Vector3d q = table.table_from_camera * p.cast<double>();
    if (inside.contains(q.head<2>())) above.push_back(static_cast<int>(i));
  }
  return above;
}

}  // namespace scenekb::perception::detail
