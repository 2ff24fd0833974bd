// Helpers shared by the engine tests: reading state and change sets as sorted text.
#pragma once

#include <cstddef>
#include <set>
#include <string>

#include "scenekb/engine/engine.h"

namespace scenekb::engine::testing {

/// An engine that scans ordered-index ranges and grids once a predicate has `min_facts` IN
/// facts (0: always; a huge number: never, so every scan is a full one).
inline Engine engine_scanning_ranges_from(std::size_t min_facts) {
  EngineOptions options;
  options.range_scan_min_facts = min_facts;
  return Engine(options);
}

/// Every IN fact as text, leaving out the engine's auxiliary predicates (`__some:...`).
inline std::set<std::string> in_facts(const Engine& engine) {
  std::set<std::string> out;
  for (FactId f : engine.facts()) {
    std::string text = engine.format(engine.atom(f));
    if (!text.starts_with("__")) out.insert(text);
  }
  return out;
}

/// A change set as "+fact" / "-fact" strings.
inline std::set<std::string> changes(const Engine& engine, const ChangeSet& set) {
  std::set<std::string> out;
  for (Change c : set) {
    std::string text = engine.format(c.atom);
    if (!text.starts_with("__")) out.insert((c.in ? "+" : "-") + text);
  }
  return out;
}

}  // namespace scenekb::engine::testing
