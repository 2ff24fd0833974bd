// One camera frame through the world model on rules/tabletop.yaml: a camera pose, 10
// recognitions of objects already known (slightly moved), 10 segments and a tick, applied to a
// KB of N objects laid out on a grid in view. The target (issue 9): at most 1 ms per frame at
// 200 objects, and a cost that grows with the objects a frame touches, not with the KB.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "scenekb/kb/world_model.h"

namespace {

using scenekb::kb::CameraPose;
using scenekb::kb::Observation;
using scenekb::kb::Recognition;
using scenekb::kb::Segment;
using scenekb::kb::Tick;
using scenekb::kb::WorldModel;

CameraPose overhead_camera() {
  // 2.5 m above the middle of the grid, looking straight down: every object in view.
  CameraPose c;
  c.position = {0, 0, 2.5};
  c.orientation = Eigen::Quaterniond(0, 1, 0, 0);  // +z of the camera is -z of the world
  c.horizontal_fov_deg = 120;
  c.vertical_fov_deg = 120;
  return c;
}

// Object i of n on a square grid, 10 cm apart, centred on the origin.
Eigen::Vector3d grid(int i, int n) {
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  const int column = i % side - side / 2;
  const int row = i / side - side / 2;
  return {0.1 * column, 0.1 * row, 0.025};
}

Recognition recognition(const Eigen::Vector3d& at, int i) {
  static const char* const kColors[] = {"red", "green", "blue", "yellow"};
  Recognition r;
  r.source = "linemod_hs";
  r.type = "cube";
  r.color = kColors[i % 4];
  r.size = "small";
  r.position = at;
  r.extents = {0.05, 0.05, 0.05};
  r.similarity = 0.97;
  return r;
}

// Frame `step` of the stream: the camera, then 10 consecutive objects of the grid, each
// recognised a little moved (a jitter of -2, 0 or +2 mm in x, so poses really change) and
// covered by a segment, then a tick.
void make_frame(std::vector<Observation>& frame, int step, int n, double t) {
  frame.clear();
  frame.push_back({t, overhead_camera()});
  for (int k = 0; k < 10; ++k) {
    const int i = (step * 10 + k) % n;
    Eigen::Vector3d at = grid(i, n);
    at.x() += 0.002 * ((step + k) % 3 - 1);
    frame.push_back({t, recognition(at, i)});
    Segment s;
    s.centroid = at;
    s.extents = {0.06, 0.06, 0.06};
    s.points = 800;
    frame.push_back({t, s});
  }
  frame.push_back({t, Tick{}});
}

void BM_Frame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WorldModel model(SCENEKB_TABLETOP_RULES);
  double t = 0;
  model.observe(Observation{t, overhead_camera()});
  for (int i = 0; i < n; ++i) model.observe(Observation{t += 0.001, recognition(grid(i, n), i)});
  std::vector<Observation> frame;
  int step = 0;
  // Warm-up: every object observed three times, so that the timed frames are the steady state
  // (an object's first observations move it less often: it starts on its grid point).
  for (; step < 3 * n / 10; ++step) {
    make_frame(frame, step, n, t += 0.033);
    model.observe(frame);
  }
  // The work a frame does: facts the rules' joins examine (rules as written; the auxiliary
  // rules of aggregates are not listed). Flat in the KB's size is the goal, as is the time.
  auto candidates = [&model] {
    std::uint64_t total = 0;
    for (scenekb::engine::RuleId r : model.engine().rules()) {
      total += model.engine().stats(r).candidates;
    }
    return total;
  };
  const std::uint64_t candidates_before = candidates();
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    state.PauseTiming();
    make_frame(frame, step++, n, t += 0.033);
    state.ResumeTiming();
    benchmark::DoNotOptimize(model.observe(frame));
  }
  state.counters["objects"] = static_cast<double>(model.objects().size());
  state.counters["candidates"] = benchmark::Counter(
      static_cast<double>(candidates() - candidates_before), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Frame)->Arg(20)->Arg(200)->Arg(2000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
