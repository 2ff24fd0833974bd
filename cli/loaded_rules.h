// The rules and facts of eval, explain, why-not and graph, loaded into an engine with the
// tabletop domain's functions: the rules first, so that a command can check its own
// arguments (a query, an atom) against them before the facts are read and applied.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "run_limits.h"
#include "scenekb/engine/builtins.h"
#include "scenekb/engine/engine.h"
#include "scenekb/rules/diagnostics.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/live_rules.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::cli {

/// The functions rule files may call: the core ones and the tabletop domain's geometry.
const engine::Builtins& domain_builtins();

/// How rule files are read: the domain's functions, the input limit.
rules::LoadOptions load_options(const Limits& limits);

/// Not movable: `live` refers to `engine`.
class LoadedRules {
 public:
  explicit LoadedRules(const Limits& limits);
  LoadedRules(const LoadedRules&) = delete;
  LoadedRules& operator=(const LoadedRules&) = delete;

  /// Reads the rule files and the facts file (none if empty), checks the facts against the rules,
  /// reports every problem of both on `err`, and applies the rules: false on an error.
  bool read(const std::vector<std::string>& rule_files, const std::string& facts_file,
            std::ostream& err);
  /// Applies the facts read: false (reported on `err`) when the engine refuses them. Their
  /// runtime issues are warnings on `err`.
  bool apply_facts(std::ostream& err);

  [[nodiscard]] engine::Engine& engine() { return engine_; }
  [[nodiscard]] rules::LiveRules& live() { return live_; }
  [[nodiscard]] const rules::RuleSet* rules() const { return live_.current(); }
  [[nodiscard]] const rules::SourceTexts& sources() const { return sources_; }

 private:
  Limits limits_;
  engine::Engine engine_;
  rules::LiveRules live_;
  rules::SourceTexts sources_;
  std::string facts_file_;
  std::optional<rules::FactsFile> facts_;
};

}  // namespace scenekb::cli
