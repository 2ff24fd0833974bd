// What a planner asks of a KB of N objects (20, 200, 2000 cubes on a grid, all in view):
// previewing a plan step (pick one object and place it on another) and a fact out, without
// committing; and a frame with a watched precondition against the same frame without. The
// aim (issue 25): costs that follow the change, not the KB; a watch that costs nothing where
// it reads nothing.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "grid_scene.h"
#include "scenekb/kb/world_model.h"

namespace {

using scenekb::kb::Hypothesis;
using scenekb::kb::Observation;
using scenekb::kb::Pick;
using scenekb::kb::PlaceOn;
using scenekb::kb::WorldModel;
using scenekb::kb::bench::grid;
using scenekb::kb::bench::make_frame;
using scenekb::kb::bench::overhead_camera;
using scenekb::kb::bench::recognition;

// A model of n objects, each seen once; its clock at `t`.
void fill(WorldModel& model, int n, double& t) {
  model.observe(Observation{t, overhead_camera()});
  for (int i = 0; i < n; ++i) model.observe(Observation{t += 0.001, recognition(grid(i, n), i)});
}

void BM_PreviewPickAndPlace(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WorldModel model(SCENEKB_TABLETOP_RULES);
  double t = 0;
  fill(model, n, t);
  Hypothesis h;
  h.act({t + 0.1, Pick{"obj1"}}).act({t + 0.2, PlaceOn{"obj1", "obj2"}});
  std::size_t changes = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    changes = model.preview(h).size();
    benchmark::DoNotOptimize(changes);
  }
  state.counters["changes"] = static_cast<double>(changes);
  state.counters["facts"] = static_cast<double>(model.engine().fact_count());
}
BENCHMARK(BM_PreviewPickAndPlace)->Arg(20)->Arg(200)->Arg(2000)->Unit(benchmark::kMicrosecond);

void BM_PreviewRetract(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WorldModel model(SCENEKB_TABLETOP_RULES);
  double t = 0;
  fill(model, n, t);
  const Hypothesis h = Hypothesis{}.retract("in_scene(obj1)");
  std::size_t changes = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    changes = model.preview(h).size();
    benchmark::DoNotOptimize(changes);
  }
  state.counters["changes"] = static_cast<double>(changes);
}
BENCHMARK(BM_PreviewRetract)->Arg(20)->Arg(200)->Arg(2000)->Unit(benchmark::kMicrosecond);

// range(1): 0 no watch, 1 a watch on the next step's preconditions, 2 a watch on a predicate
// the frame does not change.
void BM_FrameWatched(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WorldModel model(SCENEKB_TABLETOP_RULES);
  double t = 0;
  fill(model, n, t);
  std::vector<Observation> frame;
  int step = 0;
  for (; step < 3 * n / 10; ++step) {
    make_frame(frame, step, n, t += 0.033);
    model.observe(frame);
  }
  std::size_t calls = 0;
  if (state.range(1) == 1) {
    model.watch("clear(obj1), clear(obj2), handempty", [&](const auto&) { ++calls; });
  } else if (state.range(1) == 2) {
    model.watch("holding(?o)", [&](const auto&) { ++calls; });
  }
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    state.PauseTiming();
    make_frame(frame, step++, n, t += 0.033);
    state.ResumeTiming();
    benchmark::DoNotOptimize(model.observe(frame));
  }
  state.counters["callbacks"] = static_cast<double>(calls);
}
BENCHMARK(BM_FrameWatched)
    ->ArgsProduct({{20, 200, 2000}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
