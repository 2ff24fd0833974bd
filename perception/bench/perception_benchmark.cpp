// Time per 640x480 frame: rendering a tabletop of N objects, segmenting it (synthetic, and a
// real mOSD capture when ../shared/data is there), and the whole single-frame pipeline
// (segments through the rule file); LINE-MOD, pose refinement and the runner with every
// source, with 3, 6 or 12 models. The camera's rate is 30 Hz: 33 ms a frame.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/segment_relations.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/pcd.h"
#include "scenekb/perception/perception.h"
#include "scenekb/perception/pose_refinement.h"
#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/synthetic_camera.h"

namespace sp = scenekb::perception;

namespace {

// N blocks (5 cm cubes and cylinders) in rows on the table, every third on another.
sp::TabletopScene blocks(int n) {
  sp::TabletopScene scene;
  const auto cube = std::make_shared<const sp::TriangleMesh>(sp::make_box({0.05, 0.05, 0.05}));
  const auto can = std::make_shared<const sp::TriangleMesh>(sp::make_cylinder(0.025, 0.06));
  for (int i = 0; i < n; ++i) {
    const int column = i / 3 % 4, row = i / 12;
    const bool stacked = i % 3 == 2;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(
        0.1 * row - 0.05, 0.1 * column - 0.15 + 0.06 * (i % 3 == 1), stacked ? 0.075 : 0.025);
    pose.rotate(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()));
    scene.objects.push_back({i + 1, i % 4 == 3 ? can : cube, pose,
                             sp::Rgb{static_cast<std::uint8_t>(60 * (i % 4)), 120,
                                     static_cast<std::uint8_t>(200 - 40 * (i % 5))}});
  }
  return scene;
}

void BM_Render(benchmark::State& state) {
  const sp::TabletopScene scene = blocks(static_cast<int>(state.range(0)));
  sp::SyntheticCamera camera;
  const auto pose = sp::Head{}.camera_pose();
  sp::RenderedFrame frame;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    camera.render(scene, pose, frame);
    benchmark::DoNotOptimize(frame.frame.points.data());
  }
}
BENCHMARK(BM_Render)->Arg(3)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);

void BM_SegmentSynthetic(benchmark::State& state) {
  const sp::RenderedFrame f = sp::SyntheticCamera().render(blocks(static_cast<int>(state.range(0))),
                                                           sp::Head{}.camera_pose());
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    benchmark::DoNotOptimize(sp::segment_tabletop(f.frame));
  }
}
BENCHMARK(BM_SegmentSynthetic)->Arg(10)->Unit(benchmark::kMillisecond);

std::filesystem::path mosd(const char* name) {
  const char* env = std::getenv("SCENEKB_DATA");
  const std::filesystem::path data =
      env != nullptr && *env != '\0'
          ? std::filesystem::path(env)
          : std::filesystem::path(SCENEKB_SOURCE_DIR) / ".." / "shared" / "data";
  return data / "mOSD" / "test" / name;
}

// The real capture the benchmarks time (mOSD test45), or nothing, the benchmark skipped.
std::optional<sp::LabelledFrame> real_capture(benchmark::State& state) {
  const auto path = mosd("test45.pcd");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("no mOSD data (SCENEKB_DATA or ../shared/data)");
    return std::nullopt;
  }
  return sp::read_pcd(path.string());
}

void BM_SegmentRealCapture(benchmark::State& state, sp::SegmenterOptions options) {
  const std::optional<sp::LabelledFrame> input = real_capture(state);
  if (!input) return;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    benchmark::DoNotOptimize(sp::segment_tabletop(input->frame, options));
  }
}
// `convex_shape_only`: the convex split without colour (no hue cut, supervoxels blind to
// colour), to show what colour costs.
sp::SegmenterOptions with(sp::Clustering clustering, bool color = true) {
  sp::SegmenterOptions o;
  o.clustering = clustering;
  if (!color) o.color_split_hue_deg = o.supervoxel_color_importance = 0;
  return o;
}
BENCHMARK_CAPTURE(BM_SegmentRealCapture, convex, with(sp::Clustering::kConvex))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SegmentRealCapture, convex_shape_only, with(sp::Clustering::kConvex, false))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SegmentRealCapture, euclidean, with(sp::Clustering::kEuclidean))
    ->Unit(benchmark::kMillisecond);

// The table alone, for a world frame (what the runner does without a camera pose on a frame
// where segmentation is not due, when it searches the whole image).
void BM_FitTableRealCapture(benchmark::State& state) {
  const std::optional<sp::LabelledFrame> input = real_capture(state);
  if (!input) return;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    benchmark::DoNotOptimize(sp::fit_table(input->frame));
  }
}
BENCHMARK(BM_FitTableRealCapture)->Unit(benchmark::kMillisecond);

// Segmentation and one frame through a fresh world model of the rule file.
void BM_SingleFramePipeline(benchmark::State& state) {
  const sp::RenderedFrame f = sp::SyntheticCamera().render(blocks(10), sp::Head{}.camera_pose());
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    const sp::Segmentation s = sp::segment_tabletop(f.frame);
    scenekb::kb::WorldModel model(SCENEKB_TABLETOP_RULES);
    benchmark::DoNotOptimize(sp::relate_segments(s, model));
  }
}
BENCHMARK(BM_SingleFramePipeline)->Unit(benchmark::kMillisecond);

// LINE-MOD over a frame of 10 blocks, with 3, 6 or 12 trained models (blocks of four sizes
// and three colours, 72 views each), and LINE-MOD&HS.
std::vector<sp::ObjectModel> block_models(int n) {
  std::vector<sp::ObjectModel> models;
  const double sizes[] = {0.04, 0.05, 0.06, 0.07};
  const sp::Rgb colors[] = {{200, 30, 30}, {30, 180, 30}, {30, 30, 200}};
  for (int i = 0; i < n; ++i) {
    const double e = sizes[i / 3 % 4];
    sp::ObjectModel m;
    m.name = "block" + std::to_string(i);
    m.type = "cube";
    m.color = std::to_string(i % 3);
    m.size = std::to_string(e);
    m.mesh = std::make_shared<const sp::TriangleMesh>(sp::make_box({e, e, e}));
    m.rgb = colors[i % 3];
    m.extents = Eigen::Vector3d(e, e, e);
    models.push_back(m);
  }
  return models;
}

// Trained once per process and model count: the benchmark library calls a benchmark
// several times to choose its iterations, and training is not what is timed.
std::shared_ptr<const sp::LinemodRecognizer> trained(int models) {
  static std::map<int, std::shared_ptr<const sp::LinemodRecognizer>> done;
  auto& r = done[models];
  if (!r) r = std::make_shared<const sp::LinemodRecognizer>(block_models(models));
  return r;
}

void BM_Linemod(benchmark::State& state, bool with_hs) {
  const sp::LinemodRecognizer& recognizer = *trained(static_cast<int>(state.range(0)));
  const sp::RenderedFrame f = sp::SyntheticCamera().render(blocks(10), sp::Head{}.camera_pose());
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    benchmark::DoNotOptimize(with_hs ? recognizer.detect_with_hs(f.frame, 0.85)
                                     : recognizer.detect(f.frame, 0.85));
  }
  state.counters["templates"] = recognizer.templates();
}
BENCHMARK_CAPTURE(BM_Linemod, plain, false)->Arg(3)->Arg(6)->Arg(12)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Linemod, hs, true)->Arg(3)->Unit(benchmark::kMillisecond);

// Refining one block's pose against the depth, from 2 cm and 8 degrees off, with the table
// plane known.
void BM_RefinePose(benchmark::State& state) {
  const sp::TabletopScene scene = blocks(10);
  const sp::RenderedFrame f = sp::SyntheticCamera().render(scene, sp::Head{}.camera_pose());
  const Eigen::Isometry3d camera_from_world = f.camera.world_from_camera().inverse();
  Eigen::Isometry3d start = camera_from_world * scene.objects[0].pose;
  start.translation() += Eigen::Vector3d(0.015, -0.01, 0.012);
  start.linear() =
      Eigen::AngleAxisd(0.14, Eigen::Vector3d::UnitY()).toRotationMatrix() * start.linear();
  sp::RefinementOptions options;
  const Eigen::Vector3d up = camera_from_world.linear() * Eigen::Vector3d::UnitZ();
  options.support_plane =
      Eigen::Vector4d(up.x(), up.y(), up.z(), -up.dot(camera_from_world.translation()));
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    benchmark::DoNotOptimize(sp::refine_pose(f.frame, *scene.objects[0].mesh, start, options));
  }
}
BENCHMARK(BM_RefinePose)->Unit(benchmark::kMillisecond);

// The whole runner with its default sources, every source every frame: segmentation and
// LINE-MOD&HS with N models (searching around the segments), each detection's pose refined
// (plain LINE-MOD is off by default; the schedules below set its period too, unused). On a
// frame of 10 blocks, and on a real capture (mOSD test45, whose objects are not among the
// models: the search costs what it costs, and nothing is refined).
// The second argument k runs the LINE-MOD sources on every k-th frame only (their own rate,
// k / 30 s), the third the segmentation on every k-th: the time is then a mean per frame, and
// `slowest_ms` is the slowest frame of the run. The fourth starts LINE-MOD that many frames
// after the first: with both on every other frame and a start of 1, they take turns.
// A frame where LINE-MOD is due and the segmentation is not runs the quick segmentation,
// which bounds the search and, without a camera pose (the real capture), gives the table
// for the world frame.
void run_perception(benchmark::State& state, const sp::RgbdFrame& frame,
                    const std::optional<scenekb::kb::CameraPose>& camera) {
  const auto recognizer = trained(static_cast<int>(state.range(0)));
  sp::PerceptionOptions options;
  options.threshold = 0.85;
  if (state.range(1) > 1) {
    options.linemod.period_s = options.linemod_hs.period_s =
        static_cast<double>(state.range(1)) / 30;
  }
  if (state.range(2) > 1) options.segmentation.period_s = static_cast<double>(state.range(2)) / 30;
  options.linemod.start_after_s = options.linemod_hs.start_after_s =
      static_cast<double>(state.range(3)) / 30;
  sp::Perception perception(options, recognizer);
  double t = 0;
  std::size_t observations = 0;
  std::chrono::steady_clock::duration slowest{};
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    const auto start = std::chrono::steady_clock::now();
    observations = std::max(observations, perception.process(frame, camera, t).observations.size());
    slowest = std::max(slowest, std::chrono::steady_clock::now() - start);
    t += 1.0 / 30;
  }
  state.counters["observations"] = static_cast<double>(observations);
  state.counters["slowest_ms"] = std::chrono::duration<double, std::milli>(slowest).count();
}

void BM_PerceptionRunner(benchmark::State& state) {
  const sp::RenderedFrame f = sp::SyntheticCamera().render(blocks(10), sp::Head{}.camera_pose());
  run_perception(state, f.frame, f.camera);
}
BENCHMARK(BM_PerceptionRunner)
    ->Args({3, 1, 1, 0})
    ->Args({6, 1, 1, 0})
    ->Args({12, 1, 1, 0})
    ->Args({12, 2, 1, 0})
    ->Args({12, 3, 2, 0})
    ->Args({12, 2, 2, 1})
    ->Unit(benchmark::kMillisecond);

void BM_PerceptionRunnerRealCapture(benchmark::State& state) {
  const std::optional<sp::LabelledFrame> input = real_capture(state);
  if (input) run_perception(state, input->frame, std::nullopt);  // the table's frame
}
BENCHMARK(BM_PerceptionRunnerRealCapture)
    ->Args({3, 1, 1, 0})
    ->Args({12, 1, 1, 0})
    ->Args({3, 2, 1, 0})
    ->Args({3, 3, 1, 0})
    ->Args({3, 3, 2, 0})
    ->Args({12, 3, 2, 0})
    ->Args({3, 2, 2, 1})
    ->Args({12, 2, 2, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
