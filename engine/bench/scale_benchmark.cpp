// Costs that must follow the work, not its square: bulk loads with and without range-tested
// rules, adding ten thousand rules, and why_not over a wide join.
//
//   build/release/engine/bench/scale_benchmark
//
// Each iteration builds what it measures from nothing; the big loads run once (they take
// seconds), so compare runs rather than trusting one.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <random>
#include <string>
#include <vector>

#include "scenekb/engine/engine.h"

namespace scenekb::engine {
namespace {

// Bytes malloc has handed out, including the big blocks it maps directly.
std::size_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

// p(i, x) for i < n, x uniform in [0, 1). Rules: 0 none; 1 `small(A) :- p(A, X), X < 0.001`,
// which gives p an ordered index on X; 2 also `close(A, B) :- p(A, X), p(B, Y), A != B,
// abs(X - Y) < 1e-7`, a band join.
void BM_BulkLoad(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto rules = state.range(1);
  std::size_t bytes = 0;
  std::size_t facts = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    state.PauseTiming();
    const std::size_t heap_before = heap_in_use();
    auto engine = std::make_unique<Engine>();
    const PredicateId p = engine->predicate("p", 2);
    if (rules >= 1) {
      engine->add_rule(RuleBuilder("small")
                           .when("p", {var("A"), var("X")})
                           .test(ev("X") < 0.001)
                           .then("small", {var("A")}));
    }
    if (rules >= 2) {
      engine->add_rule(RuleBuilder("close")
                           .when("p", {var("A"), var("X")})
                           .when("p", {var("B"), var("Y")})
                           .test(not_equal(ev("A"), ev("B")))
                           .test(Expr::call("abs", {ev("X") - ev("Y")}) < 1e-7)
                           .then("close", {var("A"), var("B")}));
    }
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    Batch batch;
    for (std::size_t i = 0; i < n; ++i) {
      batch.assert_fact(Atom{p, {Term::integer(static_cast<std::int64_t>(i)), Term::real(u(rng))}});
    }
    state.ResumeTiming();
    engine->apply(batch);
    state.PauseTiming();
    facts = engine->fact_count();
    batch = Batch{};
    bytes = heap_in_use() - heap_before;
    engine.reset();
    state.ResumeTiming();
  }
  state.counters["facts"] = static_cast<double>(facts);
  state.counters["bytes_per_fact"] = static_cast<double>(bytes) / static_cast<double>(facts);
}
BENCHMARK(BM_BulkLoad)
    ->ArgsProduct({{100'000, 1'000'000}, {0, 1, 2}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// p{i+1}(X) :- p{i}(X), every 100th also negating an earlier one (strata grow): added as one
// batch (arg 1) or one by one in order (arg 0).
void BM_AddRules(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  std::vector<Rule> rules;
  for (int i = 0; i < n; ++i) {
    RuleBuilder r("r" + std::to_string(i));
    r.when("p" + std::to_string(i), {var("X")});
    if (i % 100 == 0 && i >= 100) r.unless("p" + std::to_string(i - 50), {sym("never")});
    rules.push_back(r.then("p" + std::to_string(i + 1), {var("X")}));
  }
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    Engine engine;
    if (state.range(1) == 1) {
      engine.add_rules(rules);
    } else {
      for (const Rule& r : rules) engine.add_rule(r);
    }
    benchmark::DoNotOptimize(engine.rules().size());
  }
}
BENCHMARK(BM_AddRules)->ArgsProduct({{10'000}, {0, 1}})->Unit(benchmark::kMillisecond);

// why_not of an 8-way join over 10 facts whose only test reads every variable: 10^8
// combinations, searched up to the budget.
void BM_WhyNotWideJoin(benchmark::State& state) {
  Engine engine;
  RuleBuilder wide("wide");
  Expr sum = ev("X0");
  for (int i = 0; i < 8; ++i) {
    wide.when("v", {var("X" + std::to_string(i))});
    if (i > 0) sum = sum + ev("X" + std::to_string(i));
  }
  engine.add_rule(wide.test(sum > 1000).then("w", {var("X0")}));
  Batch b;
  for (int i = 0; i < 10; ++i) b.assert_fact(engine.parse_atom("v(" + std::to_string(i) + ")"));
  engine.apply(b);
  const Atom asked = engine.parse_atom("w(3)");
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    WhyNot answer = engine.why_not(asked);
    benchmark::DoNotOptimize(answer.rules.size());
  }
}
BENCHMARK(BM_WhyNotWideJoin)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scenekb::engine

BENCHMARK_MAIN();
