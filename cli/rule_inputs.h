// What eval, explain, why-not and graph read: rule files and a facts file, with the limits;
// and their arguments checked against the rules before the facts are applied.
#pragma once

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>
#include <vector>

#include "loaded_rules.h"
#include "run_limits.h"
#include "scenekb/engine/atom.h"
#include "scenekb/rules/query.h"

namespace scenekb::cli {

struct RuleInputs {
  std::vector<std::string> rules;
  std::string facts;
  Limits limits;

  /// --rules (several), --facts (once), the input and engine limits.
  void declare(CLI::App& app);
};

/// `text` as a query over the loaded rules' predicates. @throws UsageError (reported on
/// `err`) for one that is not a pattern of a known predicate.
rules::Query parse_query(const std::string& text, LoadedRules& loaded, std::ostream& err);
/// Whether `text` is a ground atom of a known predicate, interning nothing. @throws
/// UsageError (reported on `err`).
void check_atom(const std::string& text, LoadedRules& loaded, std::ostream& err);
/// `text` as a ground atom of a known predicate, its symbols interned. @throws UsageError
/// (reported on `err`).
engine::Atom parse_atom(const std::string& text, LoadedRules& loaded, std::ostream& err);

}  // namespace scenekb::cli
