// Built-in functions that rule tests, assignments and update actions can call.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "scenekb/engine/term.h"

namespace scenekb::engine {

/// Thrown by a built-in function that cannot compute a value for its arguments (a symbol where
/// a number is needed, a square root of a negative number). The engine counts the failure
/// against the rule, records it in `Engine::runtime_issues()`, and treats the test as false.
class BuiltinError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A pure function over terms. It must depend only on its arguments: the engine evaluates it
/// when a rule matches and trusts the result while the matched facts stay IN. It must not
/// call an Engine (the engine is in the middle of an operation): such a call throws
/// EngineError, which counts as the function's failure.
using BuiltinFunction = std::function<Term(std::span<const Term>)>;

/// The functions that rules may call, by name. These are always present and compiled to
/// opcodes rather than called through std::function:
///
///   arithmetic   + - * / (binary), neg (unary minus), abs, min, max, sqrt, floor, ceil, pow,
///                hypot (2 or 3 arguments), sin, cos (radians), atan2(y, x) (radians, as C's)
///   comparison   < <= > >= == !=   (numbers compare by value across int and double;
///                                   symbols by their spelling, byte by byte, which gives a
///                                   deterministic order for tie-breaking; a symbol and a
///                                   number are equal to nothing and have no order)
///   logic        and or not        (non-zero numbers are true; results are the integers 0, 1)
///
/// `+ - *` of two integers give an integer; `/` and everything involving a double give a double.
/// Domains add their own functions with `add` (the tabletop domain adds geometry).
class Builtins {
 public:
  /// Arity -1 accepts any number of arguments.
  struct Entry {
    int arity;
    BuiltinFunction function;  // empty for the core functions, which are opcodes
  };

  Builtins();

  /// Registers (or replaces) a function. @throws std::invalid_argument if `name` is a core one.
  void add(std::string name, int arity, BuiltinFunction function);
  [[nodiscard]] const Entry* find(std::string_view name) const;
  [[nodiscard]] bool is_core(std::string_view name) const;
  /// All names, sorted; for diagnostics ("did you mean").
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  std::unordered_map<std::string, Entry> entries_;
};

}  // namespace scenekb::engine
