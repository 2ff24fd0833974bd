// The stack machine that runs compiled expressions. It sits in the innermost loop of every
// join, so each operation is its own case, and operands may come straight from slots or
// constants (see Compiler::fold_operands).
#include <cmath>
#include <cstdint>
#include <new>

#include "program.h"
#include "scenekb/engine/errors.h"

namespace scenekb::engine::internal {

thread_local int builtin_call_depth = 0;

namespace {

constexpr const char* kNotANumber = "a symbol where a number is needed";

// Exact three-way comparison of two integers.
int compare_numbers(const Term& a, const Term& b) {
  return (a.as_int() > b.as_int()) - (a.as_int() < b.as_int());
}

bool numbers_equal(const Term& a, const Term& b) {
  if (a.is_number() && b.is_number()) {
    if (a.is_int() && b.is_int()) return a.as_int() == b.as_int();
    return a.to_double() == b.to_double();
  }
  return a == b;
}

}  // namespace

bool Program::evaluate(const Term* slots, Term& result, std::string* error) const {
  std::vector<Term> stack(static_cast<std::size_t>(std::max(max_stack, 1)));
  return evaluate(slots, stack.data(), result, error);
}

bool Program::evaluate(const Term* slots, Term* stack, Term& result, std::string* error) const {
  int sp = 0;  // number of values on the stack
  auto fail = [&](const char* message) {
    if (error != nullptr) *error = message;
    return false;
  };
  auto fetch = [&](Source source, std::uint32_t index) -> Term {
    switch (source) {
      case Source::kSlot:
        return slots[index];
      case Source::kConst:
        return constants[index];
      case Source::kStack:
        break;
    }
    return stack[--sp];
  };
  const std::size_t n = code.size();
  for (std::size_t pc = 0; pc < n; ++pc) {
    const Instruction& in = code[pc];
    switch (in.op) {
      case OpCode::kConst:
        stack[sp++] = constants[in.operand];
        continue;
      case OpCode::kSlot:
        stack[sp++] = slots[in.operand];
        continue;
      case OpCode::kJumpIfFalse:
      case OpCode::kJumpIfTrue: {
        Term& a = stack[sp - 1];
        if (a.is_symbol()) return fail("a symbol is not a truth value");
        const bool t = is_true(a);
        if (t == (in.op == OpCode::kJumpIfTrue)) {
          a = Term::integer(t ? 1 : 0);
          pc = in.operand - 1;  // the loop's ++pc lands on operand
        } else {
          --sp;
        }
        continue;
      }
      case OpCode::kCall: {
        std::span<const Term> args(stack + sp - in.argc, in.argc);
        struct Calling {
          Calling() { ++builtin_call_depth; }
          ~Calling() { --builtin_call_depth; }
          Calling(const Calling&) = delete;
          Calling& operator=(const Calling&) = delete;
        };
        try {
          const Calling calling;
          const Term r = functions[in.operand](args);
          sp -= in.argc;
          stack[sp++] = r;
        } catch (const std::bad_alloc&) {
          throw;  // out of memory: the whole operation is undone, no test quietly fails
        } catch (const InternalError&) {
          throw;  // a bug is never a built-in's failure
        } catch (const std::exception& ex) {
          if (error != nullptr) *error = function_names[in.operand] + ": " + ex.what();
          return false;
        } catch (...) {
          // Whatever a user's function throws is its failure, like a BuiltinError: it must
          // never escape halfway through a propagation.
          if (error != nullptr) {
            *error = function_names[in.operand] + ": threw an exception of unknown type";
          }
          return false;
        }
        continue;
      }
      case OpCode::kHypot2:
      case OpCode::kHypot3: {
        const int argc = in.op == OpCode::kHypot2 ? 2 : 3;
        double sum = 0;
        for (int i = 0; i < argc; ++i) {
          const Term& a = stack[sp - argc + i];
          if (a.is_symbol()) return fail(kNotANumber);
          sum += a.to_double() * a.to_double();
        }
        sp -= argc - 1;
        stack[sp - 1] = Term::real(std::sqrt(sum));
        continue;
      }
      default:
        break;
    }
    // Unary and binary operations, with operands from the stack, slots or constants.
    Term r;
    if (in.argc == 1) {
      const Term a = fetch(in.a, in.a_index);
      switch (in.op) {
        case OpCode::kNeg:
        case OpCode::kAbs:
          if (a.is_float()) {
            r = Term::real(in.op == OpCode::kNeg ? -a.as_float() : std::fabs(a.as_float()));
          } else if (a.is_int()) {
            const std::int64_t x = a.as_int();
            if (x == INT64_MIN) return fail("integer overflow");
            r = Term::integer(in.op == OpCode::kNeg || x < 0 ? -x : x);
          } else {
            return fail(kNotANumber);
          }
          break;
        case OpCode::kSqrt:
        case OpCode::kFloor:
        case OpCode::kCeil:
        case OpCode::kSin:
        case OpCode::kCos: {
          if (a.is_symbol()) return fail(kNotANumber);
          const double x = a.to_double();
          if (in.op == OpCode::kSqrt && x < 0) return fail("sqrt of a negative number");
          r = Term::real(in.op == OpCode::kSqrt    ? std::sqrt(x)
                         : in.op == OpCode::kFloor ? std::floor(x)
                         : in.op == OpCode::kCeil  ? std::ceil(x)
                         : in.op == OpCode::kSin   ? std::sin(x)
                                                   : std::cos(x));
          break;
        }
        case OpCode::kNot:
        case OpCode::kToBool:
          if (a.is_symbol()) return fail("a symbol is not a truth value");
          r = Term::integer((in.op == OpCode::kNot) != is_true(a) ? 1 : 0);
          break;
        default:
          SCENEKB_DEMAND(false, "an unknown unary operation in compiled bytecode");
      }
      stack[sp++] = r;
      continue;
    }
    const Term b = fetch(in.b, in.b_index);
    const Term a = fetch(in.a, in.a_index);
    switch (in.op) {
      case OpCode::kEq:
      case OpCode::kNe:
        r = Term::integer((in.op == OpCode::kEq) == numbers_equal(a, b) ? 1 : 0);
        break;
      case OpCode::kLt:
      case OpCode::kLe:
      case OpCode::kGt:
      case OpCode::kGe: {
        if (a.is_symbol() != b.is_symbol()) return fail("a symbol and a number have no order");
        bool t = false;
        if (a.is_symbol()) {  // by spelling, byte by byte: deterministic tie-breaking
          int c = 0;
          if (!(a == b)) {
            c = symbols != nullptr
                    ? symbols->name(a.as_symbol()).compare(symbols->name(b.as_symbol()))
                    : (a.as_symbol().value() < b.as_symbol().value() ? -1 : 1);
          }
          t = in.op == OpCode::kLt   ? c < 0
              : in.op == OpCode::kLe ? c <= 0
              : in.op == OpCode::kGt ? c > 0
                                     : c >= 0;
        } else if (a.is_int() && b.is_int()) {  // exact, beyond 2^53 too
          const int c = compare_numbers(a, b);
          t = in.op == OpCode::kLt   ? c < 0
              : in.op == OpCode::kLe ? c <= 0
              : in.op == OpCode::kGt ? c > 0
                                     : c >= 0;
        } else {  // IEEE: every comparison with NaN is false
          const double x = a.to_double();
          const double y = b.to_double();
          t = in.op == OpCode::kLt   ? x < y
              : in.op == OpCode::kLe ? x <= y
              : in.op == OpCode::kGt ? x > y
                                     : x >= y;
        }
        r = Term::integer(t ? 1 : 0);
        break;
      }
      default: {
        if (a.is_symbol() || b.is_symbol()) return fail(kNotANumber);
        if (a.is_int() && b.is_int() && in.op != OpCode::kDiv && in.op != OpCode::kPow &&
            in.op != OpCode::kAtan2) {
          const std::int64_t x = a.as_int();
          const std::int64_t y = b.as_int();
          std::int64_t v = 0;
          bool overflow = false;
          switch (in.op) {
            case OpCode::kAdd:
              overflow = __builtin_add_overflow(x, y, &v);
              break;
            case OpCode::kSub:
              overflow = __builtin_sub_overflow(x, y, &v);
              break;
            case OpCode::kMul:
              overflow = __builtin_mul_overflow(x, y, &v);
              break;
            case OpCode::kMin:
              v = std::min(x, y);
              break;
            case OpCode::kMax:
              v = std::max(x, y);
              break;
            default:
              SCENEKB_DEMAND(false, "an unknown binary operation in compiled bytecode");
          }
          if (overflow) return fail("integer overflow");
          r = Term::integer(v);
          break;
        }
        const double x = a.to_double();
        const double y = b.to_double();
        double v = 0;
        switch (in.op) {
          case OpCode::kAdd:
            v = x + y;
            break;
          case OpCode::kSub:
            v = x - y;
            break;
          case OpCode::kMul:
            v = x * y;
            break;
          case OpCode::kDiv:
            if (y == 0.0) return fail("division by zero");
            v = x / y;
            break;
          case OpCode::kMin:
            v = std::min(x, y);
            break;
          case OpCode::kMax:
            v = std::max(x, y);
            break;
          case OpCode::kPow:
            v = std::pow(x, y);
            break;
          case OpCode::kAtan2:
            v = std::atan2(x, y);
            break;
          default:
            SCENEKB_DEMAND(false, "an unknown binary operation in compiled bytecode");
        }
        r = Term::real(v);
        break;
      }
    }
    stack[sp++] = r;
  }
  result = stack[0];
  return true;
}

}  // namespace scenekb::engine::internal
