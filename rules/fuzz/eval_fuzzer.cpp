// libFuzzer target: the whole `eval` path. The input is a rule file and a facts file separated
// by a line "---facts---"; they are checked, loaded into an engine with small limits (so that
// a runaway rule ends quickly, as a ResourceLimitError), and then every fact is explained, a
// derived atom is asked why-not, and the dependency graph is drawn. Never a crash, a hang or
// a sanitizer report; every error is typed.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "scenekb/engine/dependency_graph.h"
#include "scenekb/engine/engine.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/live_rules.h"
#include "scenekb/rules/rule_set.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string separator = "\n---facts---\n";
  const std::size_t at = input.find(separator);
  const std::string rules_text = input.substr(0, at);
  const std::string facts_text = at == std::string::npos ? "" : input.substr(at + separator.size());

  scenekb::rules::LoadOptions options;
  options.read_file = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  scenekb::rules::LoadResult r = scenekb::rules::load_rule_text("fuzz.yaml", rules_text, options);
  if (!r.rules) {
    if (scenekb::rules::format(r.diagnostics, r.sources).empty()) __builtin_trap();
    return 0;
  }
  scenekb::rules::Diagnostics d;
  scenekb::rules::FactsFile facts = scenekb::rules::parse_facts("fuzz.facts", facts_text, d);
  scenekb::rules::check_facts(facts, *r.rules, d);
  if (d.has_errors()) return 0;

  scenekb::engine::EngineOptions limits;
  limits.max_facts = 2000;
  limits.max_justifications = 20000;
  limits.why_not_budget = 2000;
  scenekb::engine::Engine engine(limits);
  scenekb::rules::LiveRules live(engine);
  if (!live.apply(*r.rules).applied) return 0;
  try {
    scenekb::rules::apply_facts(std::move(facts), engine);
  } catch (const scenekb::engine::EngineError&) {
    return 0;  // a limit, or a fact the engine refuses: typed, and the engine is as before
  }
  for (scenekb::engine::FactId f : engine.facts()) (void)engine.explain(f).to_string();
  for (const scenekb::rules::PredicateInfo& p : r.rules->predicates()) {
    if (p.role != scenekb::rules::PredicateInfo::Role::kDerived || p.arity > 4) continue;
    auto id = engine.find_predicate(p.name);
    if (!id) continue;
    scenekb::engine::Atom a{*id, {}};
    for (int i = 0; i < p.arity; ++i) a.args.push_back(engine.symbol("fuzz"));
    (void)engine.why_not(a).to_string();
  }
  (void)scenekb::engine::to_dot(engine.dependency_graph());
  return 0;
}
