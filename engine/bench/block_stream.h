// The update stream the engine's benchmarks replay: N blocks on a table, moved, stacked,
// removed and put back at random, and the timing samples they report. Shared by
// engine_benchmark (the tower rules) and shape_benchmark (rule shapes as written).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "scenekb/engine/engine.h"

namespace scenekb::engine::bench {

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

struct Block {
  std::string name;
  double x, y, z;
  bool present;
};

// A table with N blocks of side `side`: a grid of spots 6 cm apart (so neighbours are near),
// every fourth block stacked on the one before. Each update picks a random block: one that
// was removed is put back; otherwise it is removed (10%), stacked onto a block on the table
// (10%, when the draw allows) or slid a little (about 82% of updates move a block, 9% remove
// one, 9% put one back). `pose` makes a block's pose fact; block(name) goes with it.
class BlockStream {
 public:
  using PoseOf = std::function<Atom(Engine&, const Block&)>;

  BlockStream(Engine& engine, int n, std::uint64_t seed, double side, PoseOf pose)
      : engine_(engine), rng_(seed), side_(side), pose_(std::move(pose)) {
    const int columns = static_cast<int>(std::ceil(std::sqrt(n)));
    for (int i = 0; i < n; ++i) {
      const int row = i / columns;
      Block b{"b" + std::to_string(i), 0.06 * (i % columns), 0.06 * row, 0.0, true};
      if (i % 4 == 3) {
        const Block& below = blocks_.back();
        b.x = below.x;
        b.y = below.y;
        b.z = below.z + side_;
      }
      blocks_.push_back(b);
      Batch batch;
      batch.assert_fact(block(b)).assert_fact(pose_(engine_, b));
      engine_.apply(batch);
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
      batch.assert_fact(block(b)).assert_fact(pose_(engine_, b));
    } else if (r < 0.1) {
      b.present = false;
      batch.retract_fact(block(b)).retract_fact(pose_(engine_, b));
    } else if (r < 0.2 && onto_table_block(b)) {
      batch.assert_fact(pose_(engine_, b));
    } else {
      b.x += u(rng_) * 0.01 - 0.005;
      b.y += u(rng_) * 0.01 - 0.005;
      batch.assert_fact(pose_(engine_, b));
    }
    engine_.apply(batch);
  }

 private:
  Atom block(const Block& b) { return {engine_.predicate("block", 1), {engine_.symbol(b.name)}}; }

  // Stacks `b` on a random other block that stands on the table, so towers stay low and the
  // scene stays statistically the same however long the stream runs.
  bool onto_table_block(Block& b) {
    const Block& other =
        blocks_[std::uniform_int_distribution<std::size_t>(0, blocks_.size() - 1)(rng_)];
    if (&other == &b || !other.present || other.z != 0.0) return false;
    b.x = other.x;
    b.y = other.y;
    b.z = side_;
    return true;
  }

  Engine& engine_;
  std::mt19937_64 rng_;
  double side_;
  PoseOf pose_;
  std::vector<Block> blocks_;
};

}  // namespace scenekb::engine::bench
