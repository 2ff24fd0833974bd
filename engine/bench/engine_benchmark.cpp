// Per-update latency of the engine on the tabletop relations written as naive pairwise rules,
// and the cost of the cascade when the base of a tower is removed.
//
//   build/release/engine/bench/engine_benchmark
//
// Each benchmark iteration is one engine operation, timed alone (manual time); p50 and p99 of
// those timings are reported as counters, in microseconds.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "block_stream.h"
#include "tower/tower_rules.h"

namespace scenekb::engine {
namespace {

using bench::Clock;
using bench::Samples;

void BM_UpdateStream(benchmark::State& state) {
  Engine engine;
  examples::add_relation_rules(engine);
  bench::BlockStream scene(
      engine, static_cast<int>(state.range(0)), 42, examples::kSide,
      [](Engine& e, const bench::Block& b) { return examples::pose(e, b.name, b.x, b.y, b.z); });
  for (int i = 0; i < 200; ++i) scene.update();  // warm up indexes and garbage collection
  Samples samples;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    auto start = Clock::now();
    scene.update();
    auto elapsed = Clock::now() - start;
    samples.add(elapsed);
    state.SetIterationTime(std::chrono::duration<double>(elapsed).count());
  }
  samples.report(state);
  state.counters["facts"] = static_cast<double>(engine.fact_count());
}
// A fixed number of updates, so that every run replays the same stream whatever its speed.
BENCHMARK(BM_UpdateStream)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Iterations(20000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// Removing the base of a tower of height H: every on/stable above it goes, in one cascade.
// The base is put back, untimed, between iterations.
void BM_TowerBaseRemoval(benchmark::State& state) {
  const int height = static_cast<int>(state.range(0));
  Engine engine;
  examples::add_relation_rules(engine);
  for (int i = 0; i < height; ++i) {
    examples::place(engine, "t" + std::to_string(i), 0.0, 0.0, i * examples::kSide);
  }
  Batch remove;
  remove.retract_fact(examples::block(engine, "t0"))
      .retract_fact(examples::pose(engine, "t0", 0, 0, 0));
  Batch restore;
  restore.assert_fact(examples::block(engine, "t0"))
      .assert_fact(examples::pose(engine, "t0", 0, 0, 0));
  Samples samples;
  std::size_t changed = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    auto start = Clock::now();
    ChangeSet cs = engine.apply(remove);
    auto elapsed = Clock::now() - start;
    samples.add(elapsed);
    state.SetIterationTime(std::chrono::duration<double>(elapsed).count());
    changed = cs.size();
    engine.apply(restore);
  }
  samples.report(state);
  state.counters["facts_out"] = static_cast<double>(changed);
}
BENCHMARK(BM_TowerBaseRemoval)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scenekb::engine

BENCHMARK_MAIN();
