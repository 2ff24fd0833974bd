// Per-update latency of the engine on the tabletop relations written as naive pairwise rules,
// and the cost of the cascade when the base of a tower is removed.
//
//   build/release/engine/bench/engine_benchmark
//
// Each benchmark iteration is one engine operation, timed alone (manual time); p50 and p99 of
// those timings are reported as counters, in microseconds.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tower/tower_rules.h"

namespace scenekb::engine {
namespace {

using Clock = std::chrono::steady_clock;

class Samples {
 public:
  void add(Clock::duration d) {
    us_.push_back(std::chrono::duration<double, std::micro>(d).count());
  }
  void report(benchmark::State& state) {
    if (us_.empty()) return;
    std::sort(us_.begin(), us_.end());
    auto at = [&](double q) {
      return us_[static_cast<std::size_t>(q * static_cast<double>(us_.size() - 1))];
    };
    state.counters["p50_us"] = at(0.50);
    state.counters["p99_us"] = at(0.99);
    state.counters["max_us"] = us_.back();
  }

 private:
  std::vector<double> us_;
};

// A table with N blocks: a grid of spots 6 cm apart (so neighbours are near), every fourth
// block stacked on the one before. A stream of updates then picks a random block: one that
// was removed is put back; otherwise it is removed (10%), stacked onto a block on the table
// (10%, when the draw allows) or slid a little (about 82% of updates move a block, 9% remove
// one, 9% put one back).
class Scene {
 public:
  Scene(Engine& engine, int n, std::uint64_t seed) : engine_(engine), rng_(seed) {
    examples::add_relation_rules(engine_);
    const int side = static_cast<int>(std::ceil(std::sqrt(n)));
    for (int i = 0; i < n; ++i) {
      const int row = i / side;
      Block b{"b" + std::to_string(i), 0.06 * (i % side), 0.06 * row, 0.0, true};
      if (i % 4 == 3) {
        const Block& below = blocks_.back();
        b.x = below.x;
        b.y = below.y;
        b.z = below.z + examples::kSide;
      }
      blocks_.push_back(b);
      examples::place(engine_, b.name, b.x, b.y, b.z);
    }
  }

  void update() {
    std::uniform_real_distribution<double> u(0, 1);
    Block& b = blocks_[std::uniform_int_distribution<std::size_t>(0, blocks_.size() - 1)(rng_)];
    const double r = u(rng_);
    Batch batch;
    if (!b.present) {
      b.present = true;
      b.z = 0.0;
      batch.assert_fact(examples::block(engine_, b.name)).assert_fact(pose(b));
    } else if (r < 0.1) {
      b.present = false;
      batch.retract_fact(examples::block(engine_, b.name)).retract_fact(pose(b));
    } else if (r < 0.2 && onto_table_block(b)) {
      batch.assert_fact(pose(b));
    } else {
      b.x += u(rng_) * 0.01 - 0.005;
      b.y += u(rng_) * 0.01 - 0.005;
      batch.assert_fact(pose(b));
    }
    engine_.apply(batch);
  }

 private:
  struct Block {
    std::string name;
    double x, y, z;
    bool present;
  };
  Atom pose(const Block& b) { return examples::pose(engine_, b.name, b.x, b.y, b.z); }

  // Stacks `b` on a random other block that stands on the table, so towers stay low and the
  // scene stays statistically the same however long the stream runs.
  bool onto_table_block(Block& b) {
    const Block& other =
        blocks_[std::uniform_int_distribution<std::size_t>(0, blocks_.size() - 1)(rng_)];
    if (&other == &b || !other.present || other.z != 0.0) return false;
    b.x = other.x;
    b.y = other.y;
    b.z = examples::kSide;
    return true;
  }

  Engine& engine_;
  std::mt19937_64 rng_;
  std::vector<Block> blocks_;
};

void BM_UpdateStream(benchmark::State& state) {
  Engine engine;
  Scene scene(engine, static_cast<int>(state.range(0)), 42);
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
