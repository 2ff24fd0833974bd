// How the engine evaluates each rule and update: the join order, the index each scan uses
// and, when a scan walks every fact, why no test bounds it. `scenekb check --plan` prints it.
#pragma once

#include <string>
#include <vector>

#include "scenekb/engine/source_location.h"

namespace scenekb::engine {

/// One step of a plan, in the order it runs.
struct PlanStep {
  enum class Kind { kScan, kTest, kAssign, kNegation };
  Kind kind = Kind::kScan;
  std::string condition;  // as written: `pose(?b, ?xb, ?yb)`, `abs(?xa - ?xb) < 0.05`
  SourceLocation location;
  /// Scans and negations: how the facts are found (`hash index on ?b`, `grid over ?xb, ?yb`,
  /// `every fact`).
  std::string access;
  /// Scans: each band (`?xa - 0.05 <= ?xb <= ?xa + 0.05, from 12:7`), and for a scan of every
  /// fact, why each test that reads what it binds gives no band.
  std::vector<std::string> notes;
};

/// The plan of one rule from one starting point, or of one update branch.
struct PlanDescription {
  std::string owner;  // `rule on`, `update tick_decay`
  SourceLocation location;
  std::string start;  // `from a new pose(?a, ...)`, `from its trigger tick(?t)`
  std::vector<PlanStep> steps;

  /// The plan as `check --plan` prints it, a line per step and per note.
  [[nodiscard]] std::string to_string() const;
};

}  // namespace scenekb::engine
