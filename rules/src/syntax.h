// The rule language's expression-level syntax: what one `when:` item, `then:`, `on:` or `do:`
// item says, before names are resolved. Internal to scenekb::rules.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenekb/rules/diagnostics.h"

namespace scenekb::rules::internal {

/// A YAML scalar as written, with where its characters are. A scalar on one line maps its
/// offsets onto columns from `location`; one folded over several lines (a long condition
/// continued on the next line, a `>-` block) has a segment per line, so a position inside it
/// is reported on its own line. `exact` is false when the characters could not be matched to
/// the source (escape sequences): positions are then reported at the scalar's start.
struct Text {
  /// Where the characters from `offset` on are (until the next segment's offset).
  struct Segment {
    std::size_t offset = 0;
    int line = 0;
    int column = 0;
  };
  std::string text;
  SourceLocation location;
  bool exact = true;
  std::vector<Segment> segments;  // empty: one line, from `location`

  /// Where the character at `offset` is.
  [[nodiscard]] SourceLocation at(std::size_t offset) const {
    SourceLocation l = location;
    if (!exact || l.column <= 0) return l;
    if (segments.empty()) {
      l.column += static_cast<int>(offset);
      return l;
    }
    std::size_t i = 0;
    while (i + 1 < segments.size() && segments[i + 1].offset <= offset) ++i;
    l.line = segments[i].line;
    const std::size_t d = offset >= segments[i].offset ? offset - segments[i].offset : 0;
    l.column = segments[i].column + static_cast<int>(d);
    return l;
  }

  /// The characters [begin, end), with their positions.
  [[nodiscard]] Text slice(std::size_t begin, std::size_t end) const {
    Text t;
    t.text = text.substr(begin, end - begin);
    t.location = at(begin);
    t.exact = exact;
    if (!segments.empty() && exact) {
      for (std::size_t i = 0; i < segments.size(); ++i) {
        const std::size_t next = i + 1 < segments.size() ? segments[i + 1].offset : text.size();
        if (next <= begin || segments[i].offset >= end) continue;
        Segment s = segments[i];
        if (s.offset < begin) {
          s.column += static_cast<int>(begin - s.offset);
          s.offset = begin;
        }
        s.offset -= begin;
        t.segments.push_back(s);
      }
      if (t.segments.size() <= 1) t.segments.clear();
    }
    return t;
  }
};

/// An expression or pattern node. Patterns are parsed as calls; which calls are patterns is
/// decided later, when the names are known. kField is `base.name` (args[0] is the base): a
/// field of a record (`?p.x`, `pose(?a).at`).
struct Node {
  enum class Kind { kInt, kFloat, kSymbol, kString, kVariable, kParam, kWildcard, kCall, kField };
  Kind kind = Kind::kInt;
  std::int64_t int_value = 0;
  double float_value = 0;
  std::string name;  // symbol, string, variable (without '?'), parameter (without '$'), call
  std::vector<Node> args;
  SourceLocation location;
  std::size_t length = 1;  // characters spanned, for the caret
  std::size_t depth = 1;   // of the tree below and including this node
  bool infix = false;      // an operator written between its operands
  std::string label;       // an argument given by name (`type=?t`): the name
  SourceLocation label_location;
};

/// One `when:` item, or one condition inside an aggregate.
struct Condition {
  enum class Kind { kPattern, kNegated, kTest, kLet, kAggregate };
  Kind kind = Kind::kTest;
  Node node;             // the pattern (a call), the test, the let's value, the aggregate's value
  std::string variable;  // kLet, kAggregate: the variable given a value
  SourceLocation variable_location;
  SourceLocation location;  // the whole item
  std::size_t length = 1;   // kAggregate: characters spanned by the aggregate, for the caret
  // kAggregate: `let ?v = op(witness, value | conditions)`.
  std::string op;  // count, sum, min, max, argmin, argmax
  bool has_value = false;
  Node witness;  // argmin, argmax: a variable
  std::vector<Condition> conditions;
};

/// One `do:` item of an update.
struct ActionSyntax {
  enum class Kind { kCreate, kForget, kSet, kAdd, kSubtract, kClamp };
  Kind kind = Kind::kCreate;
  Node target;     // the atom created or forgotten, or the attribute `name(keys...)`
  Node value;      // kSet, kAdd, kSubtract
  Node low, high;  // kClamp
  SourceLocation location;
};

/// A syntax error inside one item: where it is and what was expected.
struct SyntaxError {
  SourceLocation location;
  std::string message;
  std::size_t length = 1;
};

/// Parsers for the item kinds. Each returns nothing and records a SyntaxError on failure.
std::optional<Condition> parse_condition(const Text& text, std::vector<SyntaxError>& errors);
std::optional<Node> parse_pattern(const Text& text, std::vector<SyntaxError>& errors);
std::optional<ActionSyntax> parse_action(const Text& text, std::vector<SyntaxError>& errors);
std::optional<Node> parse_expression(const Text& text, std::vector<SyntaxError>& errors);

/// The node as the language writes it (for messages and `explain`).
std::string to_text(const Node& n);

using rules::brief;

}  // namespace scenekb::rules::internal
