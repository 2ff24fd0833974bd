// Rule files loaded into a live engine, and reloaded while its facts stay.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scenekb/engine/engine.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::rules {

/// Owns the rules that came from rule files in one engine. `load` the first time installs
/// them; every later `load` (or `apply`) is a transactional reload:
///
///  - a file with errors changes nothing and returns its diagnostics;
///  - a rule or update that is gone, or changed (in any condition, parameter value or
///    location), is removed: the facts that only it supported go OUT, others stay;
///  - a new or changed one is added and applied to the facts already present;
///  - rules that did not change stay as they are (their conclusions do not flap);
///  - the returned change set is the net change of the whole reload.
///
/// Premises asserted in the engine are untouched. Rules added to the engine by other means
/// are not this object's and are left alone.
class LiveRules {
 public:
  /// `options.builtins`, if null, is the engine's own: functions registered there may be used.
  explicit LiveRules(engine::Engine& engine, LoadOptions options = {});

  struct Result {
    bool applied = false;  // false: nothing changed (see diagnostics)
    Diagnostics diagnostics;
    SourceTexts sources;
    engine::ChangeSet changes;
    std::vector<std::string> added;     // rules and updates new in this load
    std::vector<std::string> removed;   // gone
    std::vector<std::string> replaced;  // changed: removed, then added in their new form
  };

  /// Loads `paths` (as load_rule_files) and applies them.
  Result load(const std::vector<std::string>& paths);
  /// Applies an already loaded rule set.
  Result apply(const RuleSet& next);

  /// The rule set in effect; null before the first successful load.
  [[nodiscard]] const RuleSet* current() const { return current_ ? &*current_ : nullptr; }

 private:
  engine::Engine& engine_;
  LoadOptions options_;
  std::optional<RuleSet> current_;
  std::map<std::string, engine::RuleId> rule_ids_;
  std::map<std::string, engine::UpdateRuleId> update_ids_;
};

/// A rule as text, locations included: two rules are the same exactly when these are equal.
std::string fingerprint(const engine::Rule& rule);
std::string fingerprint(const engine::UpdateRule& rule);

}  // namespace scenekb::rules
