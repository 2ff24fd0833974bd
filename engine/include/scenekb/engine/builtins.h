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
/// One parameter of a built-in, as `scenekb builtins` lists it. A record parameter (a point,
/// a box) takes several arguments: a rule passes it as one value (`?p`, `pose(?a).at`,
/// `box(?a)`), which the rule compiler spreads into its `slots` numbers, or writes them out.
struct Parameter {
  std::string name;
  std::string type = "number";  // number, symbol, any, or the name of a record (see Record)
  int slots = 1;
  std::string unit;  // "m", "deg", ...; empty: none
};

/// What a built-in takes and gives, for people: its parameters, what it returns, one line of
/// what it computes, and the group it is listed under.
struct Signature {
  std::vector<Parameter> parameters;
  std::string returns = "number";
  std::string summary;
  std::string group;

  [[nodiscard]] int arity() const;
};

/// A record type that built-ins take, described for people (`box`: at, rotation, size).
struct RecordDoc {
  std::string name;
  std::vector<Parameter> fields;
  std::string summary;
};

class Builtins {
 public:
  /// One form of a function. A name may have several forms of different arities (the same
  /// geometry over a box as one record, or over the older flat argument list).
  struct Entry {
    int arity;                 // -1: any number
    BuiltinFunction function;  // empty for the core functions, which are opcodes
    Signature signature;
  };

  Builtins();

  /// Registers (or replaces) the form of `name` with this arity. @throws
  /// std::invalid_argument if `name` is a core function or `function` is empty.
  void add(std::string name, Signature signature, BuiltinFunction function);
  /// The same without a description (its parameters are listed as a1, a2, ...).
  void add(std::string name, int arity, BuiltinFunction function);
  /// Describes a record type that signatures name.
  void add_record(RecordDoc record);

  /// The first form of `name` (the core functions have one), or null.
  [[nodiscard]] const Entry* find(std::string_view name) const;
  /// The form of `name` that takes `arity` arguments, or null.
  [[nodiscard]] const Entry* find(std::string_view name, int arity) const;
  /// Every form of `name`, by arity.
  [[nodiscard]] std::vector<const Entry*> forms(std::string_view name) const;
  [[nodiscard]] bool is_core(std::string_view name) const;
  /// All names, sorted; for diagnostics ("did you mean").
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] const std::vector<RecordDoc>& records() const { return records_; }

 private:
  std::unordered_map<std::string, std::vector<Entry>> entries_;
  std::vector<RecordDoc> records_;
};

}  // namespace scenekb::engine
