// Frames per second of `scenekb run`: a scenario of examples/scenarios run as the command runs
// it (each frame rendered by the synthetic camera; perceived by segmentation, LINE-MOD&HS at
// 0.95 and the segment classifier, from the head's known pose; observed by the world model
// with rules/tabletop.yaml). One iteration is one frame. The counters split its time into
// the three stages, and `fps` is frames per second of wall time, against the camera's 30 Hz.
// Training the recognizer and loading the rules are not timed.
//
//     taskset -c 0 build/release/perception/bench/episode_benchmark
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <string>

#include "scenekb/kb/world_model.h"
#include "scenekb/perception/episode.h"
#include "scenekb/perception/scenario.h"
#include "scenekb/perception/scenario_state.h"

namespace sp = scenekb::perception;

namespace {

using Seconds = std::chrono::duration<double>;

void BM_RunScenario(benchmark::State& state, const std::string& file) {
  const sp::Scenario scenario = sp::read_scenario(file);
  sp::EpisodeOptions options;  // the command's defaults: threshold 0.95, every source on
  // Trained once; every restart of the episode below reuses it.
  options.recognizer = sp::Episode(scenario, options).recognizer();
  auto episode = std::make_unique<sp::Episode>(scenario, options);
  auto model = std::make_unique<scenekb::kb::WorldModel>(SCENEKB_TABLETOP_RULES);
  sp::EpisodeFrame frame;
  Seconds render{0}, perceive{0}, world{0};
  std::int64_t frames = 0;
  for (auto _ : state) {          // NOLINT(clang-analyzer-deadcode.DeadStores): benchmark idiom
    if (!episode->next(frame)) {  // the scenario is over: a fresh table and KB, untimed
      state.PauseTiming();
      episode = std::make_unique<sp::Episode>(scenario, options);
      model = std::make_unique<scenekb::kb::WorldModel>(SCENEKB_TABLETOP_RULES);
      state.ResumeTiming();
      episode->next(frame);
    }
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(model->observe(frame.perceived.observations));
    world += std::chrono::steady_clock::now() - start;
    render += frame.render_time;
    perceive += frame.perceive_time;
    ++frames;
  }
  const auto per_frame_ms = [&](Seconds s) {
    return frames == 0 ? 0.0 : 1e3 * s.count() / static_cast<double>(frames);
  };
  state.counters["render_ms"] = per_frame_ms(render);
  state.counters["perceive_ms"] = per_frame_ms(perceive);
  state.counters["world_model_ms"] = per_frame_ms(world);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

}  // namespace

// One run of each scenario, whole: as many iterations as it has frames, so the figures are
// the episode's, not its first seconds'. The stack grows to six layers; the horizontal row is
// six touching cubes; the identity episode has seven objects, of eight models.
int main(int argc, char** argv) {
  for (const char* name : {"stack", "row_horizontal", "identity"}) {
    const std::string file =
        std::string(SCENEKB_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
    const auto frames =
        static_cast<benchmark::IterationCount>(sp::frame_count(sp::read_scenario(file)));
    benchmark::RegisterBenchmark(("BM_RunScenario/" + std::string(name)).c_str(), BM_RunScenario,
                                 file)
        ->Iterations(frames)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
