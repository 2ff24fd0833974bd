// Questions written as text, as a user types them: a pattern over an engine's facts
// (`on(?x, b1)`, `pose(obj1, _, _, ?z, _, _, _, _)`) and a ground atom (`on(b2, b1)`) to
// explain. The command line's --query and explain take these; so can a program that embeds a
// world model.
//
//     rules::Query q = rules::Query::parse("on(?x, obj1)", engine);
//     for (engine::FactId f : q.facts(engine)) std::cout << engine.format(engine.atom(f));
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scenekb/engine/engine.h"
#include "scenekb/rules/diagnostics.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::rules {

/// A query or an atom that is not one: its diagnostic is at a column of the text, in the
/// "file" `name` it was given (what format() prints it under, with the text quoted).
class QueryError : public std::runtime_error {
 public:
  QueryError(Diagnostic diagnostic, std::string text);
  [[nodiscard]] const Diagnostic& diagnostic() const { return diagnostic_; }
  [[nodiscard]] const std::string& text() const { return text_; }
  /// The diagnostic with the text quoted and a caret under the column, and the count of
  /// errors, as rule files' diagnostics are printed.
  [[nodiscard]] std::string formatted() const;

 private:
  Diagnostic diagnostic_;
  std::string text_;
};

/// A pattern: a predicate and, for each argument, a value, a variable or `_`. A variable
/// named twice must be the same value in both places; a number matches a number equal to it
/// (`1` matches 1 and 1.0, as `==` does in rules).
class Query {
 public:
  /// Reads `text`. `name` is what diagnostics call it ("<query>"); `rules`, when given,
  /// suggests a known predicate for a misspelt one.
  /// @throws QueryError for text that is not a pattern, a predicate the engine does not know,
  /// another number of arguments than it has, or an argument that is an expression.
  static Query parse(std::string_view text, const engine::Engine& engine,
                     const RuleSet* rules = nullptr, const std::string& name = "<query>");

  [[nodiscard]] const std::string& predicate() const { return predicate_; }
  /// Whether `atom` (of the engine parse() was given) matches.
  [[nodiscard]] bool matches(const engine::Engine& engine, engine::AtomView atom) const;
  /// The facts that hold and match, in the engine's order.
  [[nodiscard]] std::vector<engine::FactId> facts(const engine::Engine& engine) const;

 private:
  struct Arg {
    enum class Kind { kWildcard, kVariable, kInt, kFloat, kSymbol };
    Kind kind = Kind::kWildcard;
    std::string name;  // variable or symbol
    std::int64_t int_value = 0;
    double float_value = 0;
  };
  std::string predicate_;
  std::vector<Arg> args_;
};

/// A ground atom written as text (`on(b2, b1)`, `confidence(obj1, 50)`), of a predicate the
/// engine knows, with its symbols interned in `engine` (so it can be asked about even if no
/// fact names them). @throws QueryError as Query::parse does, and for a variable or `_`, or
/// (when `rules` are given) an event.
engine::Atom parse_ground_atom(std::string_view text, engine::Engine& engine,
                               const RuleSet* rules = nullptr, const std::string& name = "<atom>");

/// Checks `text` as parse_ground_atom() does, interning nothing: for a question asked of an
/// engine that must not change (what names fresh identifiers take depends on the symbols
/// known). @throws QueryError.
void check_ground_atom(std::string_view text, const engine::Engine& engine,
                       const RuleSet* rules = nullptr, const std::string& name = "<atom>");

}  // namespace scenekb::rules
