// Answers to "why does this fact hold?" and "why does this atom not hold?".
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenekb/engine/id.h"
#include "scenekb/engine/source_location.h"

namespace scenekb::engine {

/// A variable's name and its value, as text.
using Binding = std::pair<std::string, std::string>;

/// A test of a rule body as it was evaluated for one derivation.
struct TestTrace {
  std::string expression;             // as written, e.g. `abs(?z1 - ?z2) < 0.01`
  std::vector<std::string> operands;  // values of the top-level operands, e.g. {"0.002", "0.01"}
  std::string evaluated;              // the test with those values, e.g. `0.002 < 0.01`
  std::string result;                 // "true", "false", or "error: ..."
};

/// What one match of an update rule did when its event fired: `explain` shows it for each
/// premise the update made, and Engine::history lists it for the symbols it touched. So "why
/// does this detection carry id obj3?" has an answer long after the event has gone.
struct UpdateRecord {
  std::string update;             // the update rule's name
  std::size_t alternative = 0;    // 0: its own `when:`; k >= 1: its k-th `else:` alternative
  SourceLocation location;        // where that alternative is written
  std::string event;              // the event as text, e.g. `recognition(linemod_hs, cube, ...)`
  std::string event_source;       // the event's own provenance (`linemod_hs`, `facts.yaml:3:5`)
  std::optional<double> time;     // the event's time, if it had one
  std::vector<Binding> bindings;  // every variable of the match, with its value
  std::vector<std::string> from_event;  // those of them the event gave (explain omits them)
  std::vector<std::string> conditions;  // the alternative's conditions, with those values
  std::vector<std::string> actions;     // what it did: `+in_scene(obj2)`, `-remembered(obj2)`
  /// An update triggered by a fact going IN: why that fact held when it fired (it may not
  /// hold now), `confirmed(cand1) held by rule confirmed (f.yaml:9:3) from sightings(cand1,
  /// 3)`; empty otherwise.
  std::string trigger_held;

  /// `update recognised, else 1 (at f.yaml:12:9) on recognition(...) from linemod_hs at t=2`.
  [[nodiscard]] std::string heading() const;
  /// The heading, then the bindings, conditions and actions, each on an indented line.
  [[nodiscard]] std::string to_string() const;
};

/// One step of a justification tree.
struct ExplanationNode {
  enum class Kind {
    kPremise,     // asserted from outside (perception, an update rule, the caller)
    kDerived,     // derived by `rule` from `children` (the in-list) and `absent` (the out-list)
    kSeeAbove,    // already explained earlier in the tree (the support graph is a DAG)
    kNotHolding,  // the fact is OUT: nothing to explain
    kTruncated    // derived, but deeper than the explanation goes: explain it to continue
  };
  Kind kind = Kind::kNotHolding;
  FactId fact;
  std::string atom;  // e.g. `on(b4, b3)`

  // kPremise: where it came from; for a premise an update made, what that update saw.
  std::string source;
  std::optional<double> time;
  std::optional<UpdateRecord> update;

  // kDerived: the supporting justification.
  JustificationId justification;
  std::string rule;
  SourceLocation rule_location;
  std::vector<Binding> bindings;
  std::vector<TestTrace> tests;
  std::vector<std::string> absent;  // negated atoms whose absence was used
  std::vector<ExplanationNode> children;
  /// An aggregate's result (`atom` is then the aggregate as written, ` = ` its value, and
  /// `bindings` its group): how many solutions it ranged over. They are the `children`, best
  /// first for min, max, argmin and argmax, each shown as `solution ?var=value, ...`.
  std::optional<std::size_t> aggregated;
  /// How many other justifications of this fact are also valid.
  std::size_t other_valid_justifications = 0;
  /// How many of the reasons (`children`) are not shown, past the width of the explanation.
  std::size_t omitted_children = 0;
  /// kPremise made by an update: the same number for every premise of one match, so that
  /// what the match saw is printed once (`to_string` says "as above" after that).
  std::size_t update_match = 0;
};

struct Explanation {
  ExplanationNode root;
  /// An indented tree, one step a line.
  [[nodiscard]] std::string to_string() const;
};

/// For one rule whose head unifies with the asked atom: where each candidate derivation stopped.
struct WhyNotCandidate {
  std::vector<Binding> bindings;  // bindings when the condition failed
  std::string condition;          // the failing body condition, as written
  SourceLocation location;        // of that condition, when known
  std::string reason;  // e.g. "no fact matches", "0.3 < 0.01 is false", "on(b2, b1) holds"
};

struct WhyNotRule {
  std::string rule;
  SourceLocation location;
  /// True if some candidate passed every condition (the atom is derivable by this rule now).
  bool derivable = false;
  std::vector<WhyNotCandidate> failures;
  /// True if more candidates failed than were recorded (see EngineOptions::why_not_limit).
  bool truncated = false;
  /// True if the search examined EngineOptions::why_not_budget candidate facts and stopped;
  /// `derivable` is then only known to be true, never to be false.
  bool search_stopped = false;
};

struct WhyNot {
  std::string atom;
  bool holds = false;             // the atom is IN
  bool premise = false;           // ... as a premise
  std::vector<WhyNotRule> rules;  // every rule whose head unifies with the atom
  [[nodiscard]] std::string to_string() const;
};

}  // namespace scenekb::engine
