// Facts files: premises and events for an engine, as YAML or as JSON lines.
//
// YAML:                                   JSON lines (one object a line):
//   facts:                                  {"pred": "block", "args": ["b1"]}
//     - block(b1)                           {"pred": "pose", "args": ["b1", 0.0, 0.5, 0.0]}
//     - {pred: pose, args: [b1, 0.0, 0.5, 0.0]}
//   events:                                 {"event": "seen", "args": ["b1"]}
//     - seen(b1)
//
// The same object form is what `scenekb eval --json` writes, so tools can produce and consume
// facts in one shape. In JSON a string is a symbol and a number an integer or, with a '.', a
// double.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenekb/engine/engine.h"
#include "scenekb/engine/value.h"
#include "scenekb/rules/diagnostics.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::rules {

struct FactEntry {
  std::string predicate;
  std::vector<engine::Constant> args;
  SourceLocation location;
  std::optional<double> time;  // events only: `"t": 1.5`, the time it happens (the clock)
};

struct FactsFile {
  std::vector<FactEntry> facts;
  std::vector<FactEntry> events;  // fired in order, after the facts are asserted
};

/// Reads a facts file given as text: JSON lines if its first non-blank character is '{', else
/// YAML. Problems go to `diagnostics`; what could be read is returned.
FactsFile parse_facts(const std::string& path, const std::string& text, Diagnostics& diagnostics);

/// Reads the facts file at `path` (a regular file, pipe or device, at most `max_bytes` of
/// it) and parses it, checked against `rules` when given. Its problems go to `diagnostics`,
/// and, if there are any, its text to `sources` so they can be quoted. Nothing when the file
/// cannot be read.
std::optional<FactsFile> read_facts_file(const std::string& path, std::size_t max_bytes,
                                         const RuleSet* rules, Diagnostics& diagnostics,
                                         SourceTexts& sources);

/// Checks entries against a rule set: unknown predicates are warnings (nothing reads them),
/// wrong arities and argument types are errors, an event listed as a fact (or a fact as an
/// event) is an error.
void check_facts(const FactsFile& facts, const RuleSet& rules, Diagnostics& diagnostics);

/// Asserts the facts as one batch, then fires the events one by one. Returns the change set
/// of each step.
std::vector<engine::ChangeSet> apply_facts(const FactsFile& facts, engine::Engine& engine);
/// The same, freeing each entry as soon as its atom is in the batch: for big files, the
/// entries and the batch are not held at once.
std::vector<engine::ChangeSet> apply_facts(FactsFile&& facts, engine::Engine& engine);

/// `{"pred": "on", "args": ["b3", "b2"]}`.
std::string to_json_line(const engine::Engine& engine, engine::AtomView atom);

}  // namespace scenekb::rules
