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

// One batch of N functional premises (pose and confidence of N/2 objects): each must find the
// premise with its key among those of the batch. Was O(N^2): 2.6 s for 40 000.
void BM_FunctionalBatch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    state.PauseTiming();
    Engine engine;
    engine.declare_functional("pose", 2, 1);
    engine.declare_functional("confidence", 2, 1);
    const PredicateId pose = *engine.find_predicate("pose");
    const PredicateId confidence = *engine.find_predicate("confidence");
    Batch batch;
    for (std::size_t i = 0; i < n / 2; ++i) {
      const Term o = Term::integer(static_cast<std::int64_t>(i));
      batch.assert_fact(Atom{pose, {o, Term::real(0.5)}});
      batch.assert_fact(Atom{confidence, {o, Term::integer(50)}});
    }
    state.ResumeTiming();
    engine.apply(batch);
  }
}
BENCHMARK(BM_FunctionalBatch)->Arg(40'000)->Unit(benchmark::kMillisecond);

// An update that forgets a block by key with wildcards, `forget block(?id, _, _, _)` (arg 0),
// against one naming every argument (arg 1), among N = 1000 blocks; the block is put back,
// untimed, after each. The wildcard forget used to walk every block.
void BM_ForgetByKey(benchmark::State& state) {
  Engine engine;
  engine.declare_functional("block", 4, 1);
  engine.predicate("gone", 1);
  if (state.range(0) == 0) {
    engine.add_update_rule(
        UpdateRuleBuilder("forget_any")
            .on("gone", {var("B")})
            .retract_fact("block", {ev("B"), std::nullopt, std::nullopt, std::nullopt})
            .build());
  } else {
    engine.add_update_rule(UpdateRuleBuilder("forget_exact")
                               .on("gone", {var("B")})
                               .retract_fact("block", {ev("B"), Expr(1), Expr(2), Expr(3)})
                               .build());
  }
  const PredicateId block = *engine.find_predicate("block");
  Batch all;
  for (int i = 0; i < 1000; ++i) {
    all.assert_fact(
        Atom{block, {Term::integer(i), Term::integer(1), Term::integer(2), Term::integer(3)}});
  }
  engine.apply(all);
  const Atom gone = engine.parse_atom("gone(500)");
  const Atom back{block,
                  {Term::integer(500), Term::integer(1), Term::integer(2), Term::integer(3)}};
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    engine.fire(gone);
    state.PauseTiming();
    engine.assert_fact(back);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ForgetByKey)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scenekb::engine

BENCHMARK_MAIN();
