// Loading rule files: YAML text to checked engine rules, with every problem reported at once.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scenekb/engine/builtins.h"
#include "scenekb/engine/engine.h"
#include "scenekb/engine/rule.h"
#include "scenekb/engine/value.h"
#include "scenekb/rules/diagnostics.h"

namespace scenekb::rules {

/// A named parameter (`params:`), after includes and overrides.
struct Param {
  std::string name;
  engine::Constant value;
  SourceLocation location;  // where the value in effect was written
};

/// A predicate the rule set knows: declared (`predicates:`, `events:`) or derived by a rule.
struct PredicateInfo {
  enum class Role { kPremise, kEvent, kDerived };
  std::string name;
  int arity = 0;
  Role role = Role::kPremise;
  int key = -1;  // functional in its first `key` arguments (premises only); -1: not functional
  SourceLocation location;
  /// Declared argument types (premises and events); empty for derived predicates.
  enum class Type { kAny, kNumber, kSymbol };
  std::vector<Type> types;
};

/// The rules of one or more files, checked and compiled. Every rule, update and condition
/// carries the location it was written at, so `explain` and `why_not` can point at it.
class RuleSet {
 public:
  [[nodiscard]] const std::vector<engine::Rule>& rules() const { return rules_; }
  [[nodiscard]] const std::vector<engine::UpdateRule>& updates() const { return updates_; }
  [[nodiscard]] const std::vector<Param>& params() const { return params_; }
  [[nodiscard]] const std::vector<PredicateInfo>& predicates() const { return predicates_; }
  [[nodiscard]] const PredicateInfo* find_predicate(const std::string& name) const;
  /// Every file read, included ones first.
  [[nodiscard]] const std::vector<std::string>& files() const { return files_; }
  /// How many strata the derivation rules form (1 when nothing is negated).
  [[nodiscard]] int strata() const { return strata_; }
  /// The predicates the files' `export:` sections name, in the order first written (an
  /// included file's first): what a world model reports as the scene's relations.
  [[nodiscard]] const std::vector<std::string>& exports() const { return exports_; }

  /// Declares the predicates (arities, functional keys) and adds every rule and update to
  /// `engine`. @throws engine::EngineError if the engine rejects something (it should not: the
  /// set was checked against an engine of the same kind).
  void install(engine::Engine& engine) const;
  /// Declares the predicates only.
  void declare(engine::Engine& engine) const;

 private:
  friend class Loader;
  std::vector<engine::Rule> rules_;
  std::vector<engine::UpdateRule> updates_;
  std::vector<Param> params_;
  std::vector<PredicateInfo> predicates_;
  std::vector<std::string> files_;
  std::vector<std::string> exports_;
  int strata_ = 1;
};

struct LoadOptions {
  /// The functions rules may call. Null: the engine's core functions only. A domain passes its
  /// engine's builtins (the tabletop domain adds geometry).
  const engine::Builtins* builtins = nullptr;
  /// Reads a file; null reads from disk. Tests and the fuzzer load from memory with it.
  std::function<std::optional<std::string>(const std::string& path)> read_file;
  /// A rule file larger than this is an error, not read (read_file null only).
  std::size_t max_file_bytes = std::size_t{64} << 20;
};

struct LoadResult {
  /// Present exactly when there is no error (warnings allowed).
  std::optional<RuleSet> rules;
  Diagnostics diagnostics;
  /// The text of every file read, to quote in diagnostics.
  SourceTexts sources;
};

/// Loads and checks rule files. Files later in `paths` override parameters of earlier ones
/// and may add rules, like an `include:` does.
LoadResult load_rule_files(const std::vector<std::string>& paths, const LoadOptions& options = {});

/// Loads one rule file given as text; `name` is used in diagnostics.
LoadResult load_rule_text(const std::string& name, const std::string& text,
                          const LoadOptions& options = {});

}  // namespace scenekb::rules
