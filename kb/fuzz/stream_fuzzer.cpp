// libFuzzer target: any bytes as an observation stream. Every line gives an observation or a
// located error, never a crash; every observation read is written by write_observation and
// reads back as the same line; and the world model (rules/tabletop.yaml) takes each one.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "scenekb/kb/observation_stream.h"
#include "scenekb/kb/world_model.h"

namespace {

scenekb::kb::WorldModel& model() {
  static const auto kModel = std::make_unique<scenekb::kb::WorldModel>(SCENEKB_TABLETOP_RULES);
  return *kModel;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  scenekb::rules::Diagnostics d;
  scenekb::kb::StreamOptions options;
  options.max_line_bytes = 1 << 16;
  const auto entries = scenekb::kb::read_observations(in, d, options);
  for (const scenekb::rules::Diagnostic& x : d.all())
    if (x.location.line < 1 || x.message.empty()) __builtin_trap();  // located and said
  // A fresh model for each input would cost a rule file's load: one model, whose clock a
  // stream may not move backwards, so times are taken relative to its clock.
  scenekb::kb::WorldModel& m = model();
  const double base = m.engine().now().value_or(0);
  for (const scenekb::kb::StreamEntry& e : entries) {
    const std::string line = scenekb::kb::write_observation(e.observation);
    std::istringstream again(line + "\n");
    scenekb::rules::Diagnostics d2;
    const auto back = scenekb::kb::read_observations(again, d2);
    if (!d2.empty() || back.size() != 1 ||
        scenekb::kb::write_observation(back.front().observation) != line)
      __builtin_trap();  // what is written reads back as itself
    scenekb::kb::Observation o = e.observation;
    o.t = base + 1 + (o.t > 0 && o.t < 1e6 ? o.t : 0);
    try {
      (void)m.observe(o);
    } catch (const scenekb::engine::EngineError&) {
      // A limit or a time before the model's clock: refused whole, typed.
    }
  }
  return 0;
}
