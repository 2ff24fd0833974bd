#include "scenekb/perception/pose_refinement.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

namespace scenekb::perception {

namespace {

// Nearest-neighbour queries among a few thousand points, within a distance: a dense
// grid over the points' bounds. Not PCL's ICP: its k-d tree (FLANN) opens
// an OpenMP region for every single query, which made one ICP run cost 300 ms here; this
// costs about a millisecond.
class NeighbourGrid {
 public:
  NeighbourGrid(const std::vector<Eigen::Vector3d>& points, double cell)
      : points_(points), cell_(cell) {
    if (points.empty()) throw std::invalid_argument("NeighbourGrid: no points");
    Eigen::Vector3d low = points.front(), high = low;
    for (const Eigen::Vector3d& p : points) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    origin_ = low;
    // A dense grid: over a large mesh or a spread of points, cells grow until there are at
    // most kMostCells of them (the search stays exact; it visits more points per cell).
    const Eigen::Array3d span = (high - low).array();
    while (((span / cell_).floor() + 1).prod() > kMostCells) cell_ *= 2;
    dims_ = ((span / cell_).floor() + 1).cast<int>().matrix();
    std::vector<int> count(cells() + 1, 0);
    for (const Eigen::Vector3d& p : points) ++count[cell_of(p) + 1];
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    start_ = count;
    items_.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      items_[static_cast<std::size_t>(count[cell_of(points[k])]++)] = static_cast<int>(k);
  }

  static constexpr double kMostCells = 1 << 22;

  /// The nearest point within `max_distance` of `q` (its index and squared distance), or
  /// -1. Looks ring by ring outwards and stops when no farther ring can hold a nearer point:
  /// a frame point on the surface finds its neighbour in the first ring or two.
  int nearest(const Eigen::Vector3d& q, double max_distance, double& squared) const {
    const Eigen::Vector3i c = ((q - origin_) / cell_).array().floor().cast<int>().matrix();
    const int rings = static_cast<int>(std::ceil(max_distance / cell_));
    int best = -1;
    double best_squared = max_distance * max_distance;
    for (int r = 0; r <= rings; ++r) {
      for (int z = c.z() - r; z <= c.z() + r; ++z) {
        if (z < 0 || z >= dims_.z()) continue;
        for (int y = c.y() - r; y <= c.y() + r; ++y) {
          if (y < 0 || y >= dims_.y()) continue;
          const bool inner_zy = std::abs(z - c.z()) < r && std::abs(y - c.y()) < r;
          // Inside the ring's shell only: its two x ends where y and z are inner.
          for (int x = c.x() - r; x <= c.x() + r; x += (inner_zy && r > 0) ? 2 * r : 1) {
            if (x < 0 || x >= dims_.x()) continue;
            visit(index_of(x, y, z), q, best, best_squared);
          }
        }
      }
      // Points in ring r + 1 and beyond are at least r * cell away.
      if (best >= 0 && best_squared <= (r * cell_) * (r * cell_)) break;
    }
    squared = best_squared;
    return best;
  }

 private:
  void visit(std::size_t cell, const Eigen::Vector3d& q, int& best, double& best_squared) const {
    for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
      const int item = items_[static_cast<std::size_t>(k)];
      const double d = (points_[static_cast<std::size_t>(item)] - q).squaredNorm();
      if (d <= best_squared) {
        best_squared = d;
        best = item;
      }
    }
  }
  [[nodiscard]] std::size_t index_of(int x, int y, int z) const {
    const auto w = static_cast<std::size_t>(dims_.x()), h = static_cast<std::size_t>(dims_.y());
    return static_cast<std::size_t>(x) +
           w * (static_cast<std::size_t>(y) + h * static_cast<std::size_t>(z));
  }
  [[nodiscard]] std::size_t cells() const {
    return static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  }
  [[nodiscard]] std::size_t cell_of(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i c = ((p - origin_) / cell_)
                                  .array()
                                  .floor()
                                  .cast<int>()
                                  .matrix()
                                  .cwiseMin(dims_ - Eigen::Vector3i::Ones());
    return index_of(c.x(), c.y(), c.z());
  }

  const std::vector<Eigen::Vector3d>& points_;
  double cell_;
  Eigen::Vector3d origin_;
  Eigen::Vector3i dims_;
  std::vector<int> start_, items_;  // the points of cell c are items_[start_[c] .. start_[c+1])
};

struct SurfaceSample {
  Eigen::Vector3d point, normal;
};

// Points on every triangle on a barycentric grid about `spacing` apart, with the triangle's
// outward normal (triangles are counter-clockwise seen from outside). A grid, not random
// draws: the same mesh gives the same samples.
std::vector<SurfaceSample> sample_surface(const TriangleMesh& mesh, double spacing) {
  // A mesh large against the spacing (metres of surface at millimetres) would give millions
  // of samples: the spacing grows until there are at most kMostSamples, or each triangle
  // gives only its corners.
  constexpr double kMostSamples = 200000;
  auto longest_edge = [&](const Eigen::Vector3i& t) {
    const Eigen::Vector3f a = mesh.vertices.at(static_cast<std::size_t>(t[0])),
                          b = mesh.vertices.at(static_cast<std::size_t>(t[1])),
                          c = mesh.vertices.at(static_cast<std::size_t>(t[2]));
    return static_cast<double>(std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}));
  };
  auto samples_at = [&](double s) {
    double n = 0;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const double k = std::max(1.0, std::ceil(longest_edge(t) / s));
      n += (k + 1) * (k + 2) / 2;
    }
    return n;
  };
  double longest = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) longest = std::max(longest, longest_edge(t));
  // (Past the longest edge each triangle gives its three corners, the least there can be.)
  while (spacing < longest && samples_at(spacing) > kMostSamples) spacing *= 1.5;
  std::vector<SurfaceSample> samples;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices.at(static_cast<std::size_t>(t[0])).cast<double>(),
                          b = mesh.vertices.at(static_cast<std::size_t>(t[1])).cast<double>(),
                          c = mesh.vertices.at(static_cast<std::size_t>(t[2])).cast<double>();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() == 0) continue;  // degenerate: no surface, no normal
    const int n = std::max(1, static_cast<int>(std::ceil(longest_edge(t) / spacing)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
        samples.push_back({a + u * (b - a) + v * (c - a), cross.normalized()});
      }
  }
  return samples;
}

// The samples the camera sees the outside of, under `pose` (model to camera), in the
// camera frame.
std::vector<SurfaceSample> facing_samples(const std::vector<SurfaceSample>& samples,
                                          const Eigen::Isometry3d& pose) {
  std::vector<SurfaceSample> facing;
  for (const SurfaceSample& s : samples) {
    const Eigen::Vector3d p = pose * s.point, n = pose.linear() * s.normal;
    if (n.dot(p) < 0) facing.push_back({p, n});
  }
  return facing;
}

double rotation_deg(const Eigen::Matrix3d& r) {
  return Eigen::AngleAxisd(r).angle() * 180.0 / std::numbers::pi;
}

// ICP, point to plane: the rigid motion that brings `scene` onto the surface through
// `target` (points with outward normals), pairs farther apart than `distance` left out.
// Point to plane, not point to point: on a box's flat faces point-to-point pairs slide along
// the face and need hundreds of steps; the plane distance converges in a few. Each step
// solves the linearised least squares (small rotations) about `centre`, where the object is,
// so that rotation and translation are on one scale. Empty when too few pairs remain.
std::optional<Eigen::Isometry3d> icp(const std::vector<Eigen::Vector3d>& scene,
                                     const std::vector<SurfaceSample>& target,
                                     const Eigen::Vector3d& centre, double distance, double cell,
                                     int iterations, int min_pairs) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(target.size());
  for (const SurfaceSample& t : target) points.push_back(t.point);
  const NeighbourGrid grid(points, cell);
  // Frame points with no surface within twice the distance (the table, a neighbour) cannot
  // pair within it after a step or two, and each would cost a full search every iteration.
  std::vector<Eigen::Vector3d> near;
  for (const Eigen::Vector3d& p : scene) {
    double squared = 0;
    if (grid.nearest(p, 2 * distance, squared) >= 0) near.push_back(p);
  }
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    int pairs = 0;
    for (const Eigen::Vector3d& p : near) {
      const Eigen::Vector3d moved = motion * p;
      double squared = 0;
      const int k = grid.nearest(moved, distance, squared);
      if (k < 0) continue;
      const SurfaceSample& t = target[static_cast<std::size_t>(k)];
      Eigen::Matrix<double, 6, 1> row;
      row << (moved - centre).cross(t.normal), t.normal;
      const double residual = (moved - t.point).dot(t.normal);
      normal_matrix += row * row.transpose();
      rhs -= row * residual;
      ++pairs;
    }
    if (pairs < min_pairs) return std::nullopt;
    // A little damping: a view of one face leaves the sliding along it undetermined.
    normal_matrix.diagonal().array() += 1e-9 * pairs;
    const Eigen::Matrix<double, 6, 1> x = normal_matrix.ldlt().solve(rhs);
    const Eigen::Vector3d omega = x.head<3>(), shift = x.tail<3>();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (omega.norm() > 0)
      step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
    step.translation() = centre + shift - step.linear() * centre;
    motion = step * motion;
    // Converged: a step of 10 micrometres and a hundredth of a degree, far below the depth
    // noise.
    if (shift.norm() < 1e-5 && omega.norm() < 1e-2 * std::numbers::pi / 180) break;
  }
  return motion;
}

void check(const TriangleMesh& mesh, const RefinementOptions& o) {
  if (mesh.triangles.empty()) throw std::invalid_argument("refine_pose: the mesh has no triangles");
  for (const Eigen::Vector3f& v : mesh.vertices)
    if (!v.allFinite()) throw std::invalid_argument("refine_pose: a mesh vertex is not finite");
  engine::require_valid_options("RefinementOptions", o.validate());
}

}  // namespace

engine::OptionProblems RefinementOptions::validate() const {
  engine::OptionProblems p;
  const auto require = [&](bool ok, const char* field, const char* message) {
    if (!ok) p.push_back({field, message});
  };
  require(sample_spacing > 0, "sample_spacing", "must be positive");
  require(search_margin >= 0, "search_margin", "must not be negative");
  require(!correspondence_distances.empty(), "correspondence_distances", "must not be empty");
  for (double d : correspondence_distances)
    require(d > 0, "correspondence_distances", "must all be positive");
  require(iterations >= 1, "iterations", "must be at least 1");
  require(coarse_iterations >= 1, "coarse_iterations", "must be at least 1");
  require(min_points >= 3, "min_points", "must be at least 3");
  require(max_points >= min_points, "max_points", "must be at least min_points");
  require(support_margin >= 0, "support_margin", "must not be negative");
  require(!support_plane || std::abs(support_plane->head<3>().norm() - 1) < 1e-6, "support_plane",
          "must have a unit normal");
  require(max_translation >= 0, "max_translation", "must not be negative");
  require(max_rotation_deg >= 0, "max_rotation_deg", "must not be negative");
  return p;
}

RefinedPose refine_pose(const RgbdFrame& frame, const TriangleMesh& mesh,
                        const Eigen::Isometry3d& initial, const RefinementOptions& options) {
  check(mesh, options);
  RefinedPose result;
  result.camera_from_model = initial;

  double radius = 0;
  for (const Eigen::Vector3f& v : mesh.vertices) radius = std::max(radius, v.cast<double>().norm());
  const double reach = radius + options.search_margin;
  const Eigen::Vector3d centre = initial.translation();
  std::vector<Eigen::Vector3d> scene;
  for (const Eigen::Vector3f& p : frame.points) {
    if (!p.allFinite() || (p.cast<double>() - centre).norm() > reach) continue;
    if (options.support_plane && std::abs(options.support_plane->head<3>().dot(p.cast<double>()) +
                                          (*options.support_plane)[3]) <= options.support_margin)
      continue;
    scene.push_back(p.cast<double>());
  }
  result.points = static_cast<int>(scene.size());
  if (result.points < options.min_points) return result;
  std::vector<Eigen::Vector3d> spread;
  const std::size_t stride = (scene.size() + static_cast<std::size_t>(options.max_points) - 1) /
                             static_cast<std::size_t>(options.max_points);
  for (std::size_t k = 0; k < scene.size(); k += stride) spread.push_back(scene[k]);

  // The frame's points move onto the mesh (each of them is somewhere on its surface, while
  // much of the mesh is not seen), so the motion found maps the true pose to the current
  // one: the true pose is its inverse applied to the current.
  const std::vector<SurfaceSample> samples = sample_surface(mesh, options.sample_spacing);
  // Cells of a few sample spacings: a handful of samples each.
  const double cell = 2 * options.sample_spacing;
  Eigen::Isometry3d pose = initial;
  const std::vector<double>& distances = options.correspondence_distances;
  for (std::size_t run = 0; run < distances.size(); ++run) {
    const double distance = distances[run];
    const std::vector<SurfaceSample> target = facing_samples(samples, pose);
    if (target.size() < 3) return result;
    const bool finest = run + 1 == distances.size();
    const std::optional<Eigen::Isometry3d> motion =
        icp(spread, target, pose.translation(), distance, cell,
            finest ? options.iterations : options.coarse_iterations, options.min_points);
    if (!motion) return result;
    pose = motion->inverse() * pose;
  }
  if ((pose.translation() - initial.translation()).norm() > options.max_translation ||
      rotation_deg(pose.linear() * initial.linear().transpose()) > options.max_rotation_deg)
    return result;

  // How well it fits: frame points on the refined surface, and the surface they cover.
  const double finest = options.correspondence_distances.back();
  std::vector<Eigen::Vector3d> seen;
  for (const SurfaceSample& s : facing_samples(samples, pose)) seen.push_back(s.point);
  if (seen.empty()) return result;
  const NeighbourGrid on_model(seen, cell), on_frame(scene, cell);
  int inliers = 0;
  double sum_squared = 0, squared = 0;
  for (const Eigen::Vector3d& p : scene)
    if (on_model.nearest(p, finest, squared) >= 0) {
      ++inliers;
      sum_squared += squared;
    }
  int covered = 0;
  for (const Eigen::Vector3d& s : seen)
    if (on_frame.nearest(s, finest, squared) >= 0) ++covered;
  result.converged = true;
  result.camera_from_model = pose;
  result.inlier_share = static_cast<double>(inliers) / result.points;
  result.coverage = static_cast<double>(covered) / static_cast<double>(seen.size());
  result.rms = inliers > 0 ? std::sqrt(sum_squared / inliers) : 0;
  return result;
}

}  // namespace scenekb::perception
