// Rule shapes as a person writes them against the same rules written for the indexer: a
// squared distance, a sum of abs, a sum of the scanned fact's own arguments, max, one-sided
// bounds, and the blocks world of the CLIPS comparison (docs/benchmarks.md). Each is timed on
// the block stream of engine_benchmark, at N = 100, 1000 and 3000 blocks.
//
//   build/release/engine/bench/shape_benchmark
//
// Argument 1 is the form: 0 as written, 1 hand-banded (the same relation with the `abs`
// bands the engine read before it analysed tests, or with the block's size as a constant).
// Both forms derive the same facts on this stream (`facts` counter).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "block_stream.h"

namespace scenekb::engine {
namespace {

using bench::Clock;

constexpr double kSide = 0.05;  // every block's size, also its pose's last argument
constexpr double kNear = 0.07;  // centres this close are near: the side and a 2 cm gap
constexpr double kTolerance = 0.01;

Expr xa() { return ev("XA"); }
Expr xb() { return ev("XB"); }
Expr ya() { return ev("YA"); }
Expr yb() { return ev("YB"); }
Expr abs_of(Expr e) { return Expr::call("abs", {std::move(e)}); }

// A pairwise rule over pose(B, X, Y, Z, S) with the given tests.
Rule pairwise(const std::string& name, const std::vector<Expr>& tests) {
  RuleBuilder b(name);
  b.when("pose", {var("A"), var("XA"), var("YA"), var("ZA"), var("SA")})
      .when("pose", {var("B"), var("XB"), var("YB"), var("ZB"), var("SB")})
      .test(not_equal(ev("A"), ev("B")));
  for (const Expr& t : tests) b.test(t);
  return b.then(name, {var("A"), var("B")});
}

// The abs bands a hand-banded rule adds in front of its own test.
std::vector<Expr> with_bands(Expr test) {
  return {abs_of(xa() - xb()) < kNear, abs_of(ya() - yb()) < kNear, std::move(test)};
}

enum Shape : int { kSquared, kAbsSum, kSlotSum, kMax, kOneSided, kBlocksWorld, kShapes };

const char* shape_name(int shape) {
  switch (shape) {
    case kSquared:
      return "squared distance";
    case kAbsSum:
      return "sum of abs";
    case kSlotSum:
      return "slot sum";
    case kMax:
      return "max";
    case kOneSided:
      return "one-sided bounds";
    default:
      return "blocks world";
  }
}

void add_rules(Engine& engine, int shape, bool banded) {
  engine.declare_functional("pose", 5, 1);
  const Expr dx = xa() - xb();
  const Expr dy = ya() - yb();
  switch (shape) {
    case kSquared: {
      Expr t = dx * dx + dy * dy < kNear * kNear;
      engine.add_rule(pairwise("near", banded ? with_bands(t) : std::vector<Expr>{t}));
      break;
    }
    case kAbsSum: {
      Expr t = abs_of(dx) + abs_of(dy) < kNear;
      engine.add_rule(pairwise("near", banded ? with_bands(t) : std::vector<Expr>{t}));
      break;
    }
    case kSlotSum: {
      // A stands against B's +x face: its centre one 1 cm gap beyond B's far side.
      Expr beside = banded ? abs_of(xa() - xb() - (kSide + 0.01)) < 0.006
                           : abs_of(xa() - (xb() + ev("SB")) - 0.01) < 0.006;
      engine.add_rule(pairwise(
          "beside", {beside, abs_of(dy) < 0.006, abs_of(ev("ZA") - ev("ZB")) < kTolerance}));
      break;
    }
    case kMax: {
      Expr t = Expr::call("max", {abs_of(dx), abs_of(dy)}) < kNear;
      engine.add_rule(pairwise("near", banded ? with_bands(t) : std::vector<Expr>{t}));
      break;
    }
    case kOneSided:
      if (banded) {
        engine.add_rule(pairwise("near", {abs_of(dx) < kNear, abs_of(dy) < kNear}));
      } else {
        engine.add_rule(pairwise("near", {xb() > xa() - kNear, xb() < xa() + kNear,
                                          yb() > ya() - kNear, yb() < ya() + kNear}));
      }
      break;
    default: {
      // onTable, on (the top of the block below: its z plus its size), near (a squared
      // distance at one level) and stable, recursive.
      engine.add_rule(RuleBuilder("on_table")
                          .when("pose", {var("B"), any(), any(), var("Z"), any()})
                          .test(abs_of(ev("Z")) < kTolerance)
                          .then("onTable", {var("B")}));
      Expr on_z = banded ? abs_of(ev("ZA") - ev("ZB") - kSide) < kTolerance
                         : abs_of(ev("ZA") - (ev("ZB") + ev("SB"))) < kTolerance;
      engine.add_rule(pairwise("on", {on_z, abs_of(dx) < kSide / 2, abs_of(dy) < kSide / 2}));
      Expr near = dx * dx + dy * dy < kNear * kNear;
      std::vector<Expr> near_tests = banded ? with_bands(near) : std::vector<Expr>{near};
      near_tests.push_back(abs_of(ev("ZA") - ev("ZB")) < kTolerance);
      engine.add_rule(pairwise("near", near_tests));
      engine.add_rule(
          RuleBuilder("stable_on_table").when("onTable", {var("B")}).then("stable", {var("B")}));
      engine.add_rule(RuleBuilder("stable_on_stable")
                          .when("on", {var("A"), var("B")})
                          .when("stable", {var("B")})
                          .then("stable", {var("A")}));
    }
  }
}

Atom pose(Engine& engine, const bench::Block& b) {
  return {engine.predicate("pose", 5),
          {engine.symbol(b.name), Term::real(b.x), Term::real(b.y), Term::real(b.z),
           Term::real(kSide)}};
}

void BM_Shape(benchmark::State& state) {
  const int shape = static_cast<int>(state.range(0));
  const bool banded = state.range(1) != 0;
  Engine engine;
  add_rules(engine, shape, banded);
  bench::BlockStream stream(engine, static_cast<int>(state.range(2)), 42, kSide, pose);
  for (int i = 0; i < 200; ++i) stream.update();  // warm up indexes and garbage collection
  bench::Samples samples;
  std::uint64_t candidates = 0;
  for (RuleId r : engine.rules()) candidates -= engine.stats(r).candidates;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    auto start = Clock::now();
    stream.update();
    auto elapsed = Clock::now() - start;
    samples.add(elapsed);
    state.SetIterationTime(std::chrono::duration<double>(elapsed).count());
  }
  for (RuleId r : engine.rules()) candidates += engine.stats(r).candidates;
  samples.report(state);
  state.SetLabel(std::string(shape_name(shape)) + (banded ? ", hand-banded" : ", as written"));
  state.counters["facts"] = static_cast<double>(engine.fact_count());
  state.counters["candidates"] =
      static_cast<double>(candidates) / static_cast<double>(state.iterations());
}
// A fixed number of updates, so that every run replays the same stream whatever its speed.
BENCHMARK(BM_Shape)
    ->ArgsProduct({{kSquared, kAbsSum, kSlotSum, kMax, kOneSided, kBlocksWorld},
                   {0, 1},
                   {100, 1000, 3000}})
    ->Iterations(10000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scenekb::engine

BENCHMARK_MAIN();
