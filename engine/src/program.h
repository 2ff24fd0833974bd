// Compiled expressions: a small stack machine over Terms. Rule tests run in the innermost loop
// of every join, so they are flattened to bytecode once when the rule is added, and evaluated
// without allocating.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scenekb/engine/builtins.h"
#include "scenekb/engine/expr.h"
#include "scenekb/engine/term.h"

namespace scenekb::engine::internal {

enum class OpCode : std::uint8_t {
  kConst,  // push constants[operand]
  kSlot,   // push slots[operand]
  kAdd,
  kSub,
  kMul,
  kDiv,
  kNeg,
  kLt,
  kLe,
  kGt,
  kGe,
  kEq,
  kNe,
  kNot,
  kToBool,
  kJumpIfFalse,  // if top is false: replace it by 0 and jump to operand; else pop
  kJumpIfTrue,   // if top is true: replace it by 1 and jump to operand; else pop
  kAbs,
  kMin,
  kMax,
  kSqrt,
  kFloor,
  kCeil,
  kPow,
  kHypot2,
  kHypot3,
  kSin,
  kCos,
  kAtan2,
  kCall,  // call functions[operand] with argc arguments
};

struct CoreFunction {
  const char* name;
  int arity;  // -1: 2 or 3 (hypot)
  OpCode op;
};
std::span<const CoreFunction> core_functions();
const CoreFunction* find_core_function(std::string_view name);

/// Where an operation finds an operand: popped from the stack, or read from a slot or a
/// constant directly (the compiler folds such pushes into the operation).
enum class Source : std::uint8_t { kStack, kSlot, kConst };

struct Instruction {
  OpCode op;
  std::uint16_t argc = 0;
  std::uint32_t operand = 0;  // kConst, kSlot: index; jumps: target; kCall: function
  Source a = Source::kStack;  // first operand of a unary or binary operation
  Source b = Source::kStack;  // second operand of a binary operation
  std::uint32_t a_index = 0;
  std::uint32_t b_index = 0;
};

class Program {
 public:
  std::vector<Instruction> code;
  std::vector<Term> constants;
  std::vector<BuiltinFunction> functions;  // copies, so a later Builtins::add cannot dangle
  std::vector<std::string> function_names;
  int max_stack = 0;
  /// The engine's symbols, to order two symbols by their names (`?a < ?b`).
  const SymbolTable* symbols = nullptr;

  /// Evaluates with variables read from `slots`, using `stack` (at least max_stack terms) as
  /// scratch. Returns false (and sets *error) on a type error, a division by zero, or a
  /// built-in that threw.
  bool evaluate(const Term* slots, Term* stack, Term& result, std::string* error) const;
  /// The same with a stack of its own; for code outside the join loop.
  bool evaluate(const Term* slots, Term& result, std::string* error) const;
};

/// Maps a variable name to its slot, or -1 if the variable is not bound at this point.
using SlotLookup = std::function<int(const std::string&)>;

/// Compiles `expr`. @throws RuleError naming the unknown function, the wrong arity or the
/// unbound variable, at the expression's location (or `fallback` if it has none).
Program compile(const Expr& expr, const SlotLookup& slot_of, SymbolTable& symbols,
                const Builtins& builtins, const SourceLocation& fallback);

/// The term a rule constant denotes, interning symbols.
Term to_term(const Constant& constant, SymbolTable& symbols);

/// Adds the names of the variables used in `expr` to `out` (in first-use order, no repeats).
void collect_variables(const Expr& expr, std::vector<std::string>& out);

/// How deep this thread is in calls of user built-in functions: while it is above 0, every
/// Engine call throws (a built-in must be pure, and the engine is in the middle of an
/// operation).
extern thread_local int builtin_call_depth;

/// Truthiness of a test result: a non-zero number. Symbols are not booleans.
inline bool is_true(const Term& t) {
  if (t.is_int()) return t.as_int() != 0;
  if (t.is_float()) return t.as_float() != 0.0;
  return false;
}

}  // namespace scenekb::engine::internal
