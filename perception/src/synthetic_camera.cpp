#include "scenekb/perception/synthetic_camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "rasterizer.h"

namespace scenekb::perception {

namespace {

constexpr double kTableThickness = 0.03;

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

Eigen::Vector3f albedo_of(const Rgb& c) { return Eigen::Vector3f(c[0], c[1], c[2]) / 255.0F; }

void draw_mesh(detail::Raster& raster, const Intrinsics& k, const TriangleMesh& mesh,
               const Eigen::Isometry3d& camera_from_model, const Rgb& color, int owner) {
  std::vector<Eigen::Vector3f> in_camera;
  in_camera.reserve(mesh.vertices.size());
  const Eigen::Isometry3f t = camera_from_model.cast<float>();
  for (const Eigen::Vector3f& v : mesh.vertices) in_camera.push_back(t * v);
  const bool per_vertex = mesh.vertex_colors.size() == mesh.vertices.size();
  const Eigen::Vector3f flat = albedo_of(color);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3f v[3] = {in_camera[tri[0]], in_camera[tri[1]], in_camera[tri[2]]};
    const Eigen::Vector3f a[3] = {per_vertex ? albedo_of(mesh.vertex_colors[tri[0]]) : flat,
                                  per_vertex ? albedo_of(mesh.vertex_colors[tri[1]]) : flat,
                                  per_vertex ? albedo_of(mesh.vertex_colors[tri[2]]) : flat};
    detail::draw_triangle(raster, k, v, a, owner);
  }
}

// Noise for a whole image, a million draws, must cost nanoseconds each: normal deviates are
// drawn once per frame into a table (from std::mt19937_64 seeded by the options' seed) and
// read in the order of a xorshift generator seeded the same way. Deterministic, and for
// noise of a few levels or millimetres indistinguishable from fresh draws.
class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ULL + 1) {
    std::mt19937_64 engine(seed);
    std::normal_distribution<float> normal(0.0F, 1.0F);
    for (float& x : table_) x = normal(engine);
  }
  double normal() { return table_[next() & (kSize - 1)]; }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  static constexpr std::size_t kSize = 1U << 16;
  std::uint64_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return state_;
  }
  std::uint64_t state_;
  std::vector<float> table_ = std::vector<float>(kSize);
};

// Kinect depth noise (Nguyen et al. 2012): axial sigma in metres at depth z.
double axial_sigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

// Fills the frame's points from the depth image, reusing their storage (frame_from_depth
// allocates).
void back_project(const Intrinsics& k, const std::vector<float>& depth, RgbdFrame& frame) {
  frame.width = k.width;
  frame.height = k.height;
  frame.intrinsics = k;
  frame.points.resize(depth.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const float z = depth[i];
      frame.points[i] = z > 0 ? Eigen::Vector3f(static_cast<float>((u - k.cx) * z / k.fx),
                                                static_cast<float>((v - k.cy) * z / k.fy), z)
                              : Eigen::Vector3f(nan, nan, nan);
    }
  }
}

void validate(const TabletopScene& scene) {
  for (const SceneObject& o : scene.objects) {
    if (o.id <= 0)
      throw std::invalid_argument("SyntheticCamera: object ids must be positive (got " +
                                  std::to_string(o.id) + ")");
    if (!o.mesh)
      throw std::invalid_argument("SyntheticCamera: object " + std::to_string(o.id) +
                                  " has no mesh");
    for (const Eigen::Vector3i& t : o.mesh->triangles)
      if ((t.array() < 0).any() || (t.array() >= static_cast<int>(o.mesh->vertices.size())).any())
        throw std::invalid_argument("SyntheticCamera: object " + std::to_string(o.id) +
                                    "'s mesh names a vertex it does not have");
  }
}

}  // namespace

kb::CameraPose Head::camera_pose(const Intrinsics& intrinsics) const {
  // Pan and tilt 0: the optical axis (camera z) along world x, camera x (right) along
  // world -y, camera y (down) along world -z.
  Eigen::Matrix3d level;
  level.col(0) = -Eigen::Vector3d::UnitY();
  level.col(1) = -Eigen::Vector3d::UnitZ();
  level.col(2) = Eigen::Vector3d::UnitX();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(radians(pan_deg), Eigen::Vector3d::UnitZ()) * level *
                            Eigen::AngleAxisd(-radians(tilt_deg), Eigen::Vector3d::UnitX());
  kb::CameraPose pose;
  pose.position = position;
  pose.orientation = Eigen::Quaterniond(r).normalized();
  pose.horizontal_fov_deg = intrinsics.horizontal_fov_deg();
  pose.vertical_fov_deg = intrinsics.vertical_fov_deg();
  return pose;
}

struct SyntheticCamera::Buffers {
  Buffers(int width, int height) : raster(width, height) {}
  detail::Raster raster;
  std::vector<float> depth;
};

SyntheticCamera::~SyntheticCamera() = default;
SyntheticCamera::SyntheticCamera(SyntheticCamera&&) noexcept = default;
SyntheticCamera& SyntheticCamera::operator=(SyntheticCamera&&) noexcept = default;

SyntheticCamera::SyntheticCamera(Intrinsics intrinsics, RenderOptions options)
    : intrinsics_(intrinsics), options_(std::move(options)) {
  if (intrinsics_.width <= 0 || intrinsics_.height <= 0 || !(intrinsics_.fx > 0) ||
      !(intrinsics_.fy > 0))
    throw std::invalid_argument(
        "SyntheticCamera: the image size and focal lengths must be positive");
  check(options_);
  buffers_ = std::make_unique<Buffers>(intrinsics_.width, intrinsics_.height);
}

void SyntheticCamera::check(const RenderOptions& o) {
  if (o.noise_scale < 0 || o.edge_jump <= 0 || o.edge_dropout < 0 || o.edge_dropout > 1 ||
      o.illumination < 0 || o.ambient < 0 || o.ambient > 1 || o.color_noise < 0 ||
      o.light_direction.norm() == 0)
    throw std::invalid_argument("SyntheticCamera: a RenderOptions value is out of range");
}

void SyntheticCamera::set_options(const RenderOptions& options) {
  if (!buffers_) throw std::logic_error("SyntheticCamera: used after being moved from");
  check(options);
  options_ = options;
}

RenderedFrame SyntheticCamera::render(const TabletopScene& scene, const kb::CameraPose& camera) {
  RenderedFrame out;
  render(scene, camera, out);
  return out;
}

void SyntheticCamera::render(const TabletopScene& scene, const kb::CameraPose& camera,
                             RenderedFrame& out) {
  validate(scene);
  const Intrinsics& k = intrinsics_;
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera().inverse();

  if (!buffers_) throw std::logic_error("SyntheticCamera: used after being moved from");
  detail::Raster& raster = buffers_->raster;
  raster.clear();
  if (scene.table_size) {
    const TriangleMesh slab =
        make_box(Eigen::Vector3d(scene.table_size->x(), scene.table_size->y(), kTableThickness));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0, 0, -kTableThickness / 2);
    draw_mesh(raster, k, slab, camera_from_world * pose, scene.table_color, kTable);
  }
  for (const SceneObject& o : scene.objects)
    draw_mesh(raster, k, *o.mesh, camera_from_world * o.pose, o.color, o.id);

  const std::size_t pixels = raster.depth.size();
  NoiseSource random(options_.seed);
  const Eigen::Vector3f light =
      (camera_from_world.linear() * options_.light_direction.normalized()).cast<float>();

  out.camera = camera;
  out.camera.horizontal_fov_deg = k.horizontal_fov_deg();
  out.camera.vertical_fov_deg = k.vertical_fov_deg();
  out.object_at = raster.owner;
  out.true_depth = raster.depth;

  std::vector<Rgb>& colors = out.frame.colors;
  colors.assign(pixels, Rgb{0, 0, 0});
  for (std::size_t i = 0; i < pixels; ++i) {
    if (raster.owner[i] == 0) continue;
    const float diffuse = std::max(0.0F, raster.normal[i].dot(light));
    const auto shade = static_cast<float>(options_.illumination *
                                          (options_.ambient + (1 - options_.ambient) * diffuse));
    for (int c = 0; c < 3; ++c) {
      const double level =
          raster.albedo[i][c] * shade * 255.0 + options_.color_noise * random.normal();
      colors[i][c] = static_cast<std::uint8_t>(std::clamp(std::lround(level), 0L, 255L));
    }
  }

  std::vector<float>& depth = buffers_->depth;
  depth.assign(pixels, 0.0F);
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * k.width + x;
      const float z = raster.depth[i];
      if (z == 0) continue;
      bool at_edge = false;
      const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
      for (int n = 0; n < 4 && !at_edge; ++n) {
        const int nx = x + dx[n], ny = y + dy[n];
        if (nx < 0 || ny < 0 || nx >= k.width || ny >= k.height) continue;
        const float nz = raster.depth[static_cast<std::size_t>(ny) * k.width + nx];
        at_edge = nz == 0 || std::abs(nz - z) > options_.edge_jump;
      }
      if (at_edge && random.uniform() < options_.edge_dropout) continue;
      const double noisy = z + options_.noise_scale * axial_sigma(z) * random.normal();
      depth[i] = static_cast<float>(std::max(noisy, 1e-3));
    }
  }
  back_project(k, depth, out.frame);
}

}  // namespace scenekb::perception
