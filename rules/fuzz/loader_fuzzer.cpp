// libFuzzer target: any text given to the rule loader (and to the facts reader) must give
// diagnostics or a rule set, never a crash, a hang or a sanitizer report. Built with clang
// and -DSCENEKB_BUILD_FUZZERS=ON; .ci/run runs it for a bounded time on tests/rules/*.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "scenekb/engine/engine.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/rule_set.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  scenekb::rules::LoadOptions options;
  // Includes resolve to nothing: the fuzzer must not read the disk.
  options.read_file = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  scenekb::rules::LoadResult r = scenekb::rules::load_rule_text("fuzz.yaml", text, options);
  const std::string shown = scenekb::rules::format(r.diagnostics, r.sources);
  if (r.rules) {
    scenekb::engine::Engine engine;
    r.rules->install(engine);
    scenekb::rules::Diagnostics facts_diagnostics;
    const scenekb::rules::FactsFile facts =
        scenekb::rules::parse_facts("fuzz.yaml", text, facts_diagnostics);
    scenekb::rules::check_facts(facts, *r.rules, facts_diagnostics);
  } else {
    scenekb::rules::Diagnostics facts_diagnostics;
    (void)scenekb::rules::parse_facts("fuzz.yaml", text, facts_diagnostics);
  }
  if (!r.rules && shown.empty()) __builtin_trap();  // a failed load always says why
  return 0;
}
