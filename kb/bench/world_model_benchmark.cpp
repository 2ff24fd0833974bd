// One camera frame through the world model on rules/tabletop.yaml: a camera pose, 10
// recognitions of objects already known (slightly moved), 10 segments and a tick, applied to a
// KB of N objects laid out on a grid in view. The target (issue 9): at most 1 ms per frame at
// 200 objects, and a cost that grows with the objects a frame touches, not with the KB.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "grid_scene.h"
#include "scenekb/kb/world_model.h"

namespace {

using scenekb::kb::Observation;
using scenekb::kb::WorldModel;
using scenekb::kb::bench::grid;
using scenekb::kb::bench::make_frame;
using scenekb::kb::bench::overhead_camera;
using scenekb::kb::bench::recognition;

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
