#include "program.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "scenekb/engine/errors.h"

namespace scenekb::engine::internal {

namespace {

constexpr std::array kCore = {
    CoreFunction{"+", 2, OpCode::kAdd},         CoreFunction{"-", 2, OpCode::kSub},
    CoreFunction{"*", 2, OpCode::kMul},         CoreFunction{"/", 2, OpCode::kDiv},
    CoreFunction{"neg", 1, OpCode::kNeg},       CoreFunction{"<", 2, OpCode::kLt},
    CoreFunction{"<=", 2, OpCode::kLe},         CoreFunction{">", 2, OpCode::kGt},
    CoreFunction{">=", 2, OpCode::kGe},         CoreFunction{"==", 2, OpCode::kEq},
    CoreFunction{"!=", 2, OpCode::kNe},         CoreFunction{"and", 2, OpCode::kJumpIfFalse},
    CoreFunction{"or", 2, OpCode::kJumpIfTrue}, CoreFunction{"not", 1, OpCode::kNot},
    CoreFunction{"abs", 1, OpCode::kAbs},       CoreFunction{"min", 2, OpCode::kMin},
    CoreFunction{"max", 2, OpCode::kMax},       CoreFunction{"sqrt", 1, OpCode::kSqrt},
    CoreFunction{"floor", 1, OpCode::kFloor},   CoreFunction{"ceil", 1, OpCode::kCeil},
    CoreFunction{"pow", 2, OpCode::kPow},       CoreFunction{"hypot", -1, OpCode::kHypot2},
};

class Compiler {
 public:
  Compiler(const SlotLookup& slot_of, SymbolTable& symbols, const Builtins& builtins,
           const SourceLocation& fallback)
      : slot_of_(slot_of), symbols_(symbols), builtins_(builtins), fallback_(fallback) {}

  Program run(const Expr& e) {
    emit(e);
    return std::move(program_);
  }

 private:
  [[noreturn]] void fail(const Expr& e, const std::string& message) const {
    throw RuleError(message, e.location.known() ? e.location : fallback_);
  }

  void push(Instruction i, int stack_delta) {
    program_.code.push_back(i);
    depth_ += stack_delta;
    program_.max_stack = std::max(program_.max_stack, depth_);
  }

  void emit(const Expr& e) {
    switch (e.kind()) {
      case Expr::Kind::kConstant:
        program_.constants.push_back(to_term(e.constant_value(), symbols_));
        push({OpCode::kConst, 0, static_cast<std::uint32_t>(program_.constants.size() - 1)}, 1);
        return;
      case Expr::Kind::kVariable: {
        int slot = slot_of_(e.name());
        if (slot < 0) fail(e, "variable ?" + e.name() + " is not bound by an earlier condition");
        push({OpCode::kSlot, 0, static_cast<std::uint32_t>(slot)}, 1);
        return;
      }
      case Expr::Kind::kCall:
        emit_call(e);
        return;
    }
  }

  void emit_call(const Expr& e) {
    const std::string& name = e.name();
    const auto argc = static_cast<int>(e.args().size());
    if (const CoreFunction* core = find_core_function(name)) {
      bool arity_ok = core->arity < 0 ? (argc == 2 || argc == 3) : argc == core->arity;
      if (!arity_ok) {
        fail(e, "'" + name + "' takes " +
                    (core->arity < 0 ? std::string("2 or 3") : std::to_string(core->arity)) +
                    " argument(s), got " + std::to_string(argc));
      }
      if (core->op == OpCode::kJumpIfFalse || core->op == OpCode::kJumpIfTrue) {
        emit(e.args()[0]);
        std::size_t jump = program_.code.size();
        push({core->op, 0, 0}, -1);  // pops on fall-through
        emit(e.args()[1]);
        push({OpCode::kToBool, 0, 0}, 0);
        program_.code[jump].operand = static_cast<std::uint32_t>(program_.code.size());
        return;
      }
      for (const Expr& a : e.args()) emit(a);
      OpCode op = core->op;
      if (op == OpCode::kHypot2 && argc == 3) op = OpCode::kHypot3;
      push({op, static_cast<std::uint16_t>(argc), 0}, 1 - argc);
      return;
    }
    const Builtins::Entry* entry = builtins_.find(name);
    if (entry == nullptr) fail(e, "unknown function '" + name + "'");
    if (entry->arity >= 0 && argc != entry->arity) {
      fail(e, "'" + name + "' takes " + std::to_string(entry->arity) + " argument(s), got " +
                  std::to_string(argc));
    }
    for (const Expr& a : e.args()) emit(a);
    program_.functions.push_back(entry->function);
    program_.function_names.push_back(name);
    push({OpCode::kCall, static_cast<std::uint16_t>(argc),
          static_cast<std::uint32_t>(program_.functions.size() - 1)},
         1 - argc);
  }

  const SlotLookup& slot_of_;
  SymbolTable& symbols_;
  const Builtins& builtins_;
  const SourceLocation& fallback_;
  Program program_;
  int depth_ = 0;
};

const char* type_error(const Term& t) {
  return t.is_symbol() ? "a symbol where a number is needed" : nullptr;
}

}  // namespace

std::span<const CoreFunction> core_functions() { return kCore; }

const CoreFunction* find_core_function(std::string_view name) {
  for (const CoreFunction& f : kCore) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

Term to_term(const Constant& c, SymbolTable& symbols) {
  if (c.is_symbol()) return Term::symbol(symbols.intern(c.symbol_name()));
  if (c.is_int()) return Term::integer(c.int_value());
  return Term::real(c.float_value());
}

void collect_variables(const Expr& expr, std::vector<std::string>& out) {
  if (expr.kind() == Expr::Kind::kVariable) {
    if (std::find(out.begin(), out.end(), expr.name()) == out.end()) out.push_back(expr.name());
  } else if (expr.kind() == Expr::Kind::kCall) {
    for (const Expr& a : expr.args()) collect_variables(a, out);
  }
}

Program compile(const Expr& expr, const SlotLookup& slot_of, SymbolTable& symbols,
                const Builtins& builtins, const SourceLocation& fallback) {
  return Compiler(slot_of, symbols, builtins, fallback).run(expr);
}

namespace {

// Numeric comparison that is exact for two integers and by value otherwise.
int compare_numbers(const Term& a, const Term& b) {
  if (a.is_int() && b.is_int()) return (a.as_int() > b.as_int()) - (a.as_int() < b.as_int());
  double x = a.to_double();
  double y = b.to_double();
  return (x > y) - (x < y);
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
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  const std::size_t n = code.size();
  for (std::size_t pc = 0; pc < n; ++pc) {
    const Instruction& in = code[pc];
    switch (in.op) {
      case OpCode::kConst:
        stack[sp++] = constants[in.operand];
        break;
      case OpCode::kSlot:
        stack[sp++] = slots[in.operand];
        break;
      case OpCode::kAdd:
      case OpCode::kSub:
      case OpCode::kMul:
      case OpCode::kDiv:
      case OpCode::kMin:
      case OpCode::kMax:
      case OpCode::kPow: {
        const Term b = stack[--sp];
        const Term a = stack[sp - 1];
        if (const char* e = type_error(a)) return fail(e);
        if (const char* e = type_error(b)) return fail(e);
        if (a.is_int() && b.is_int() && in.op != OpCode::kDiv && in.op != OpCode::kPow) {
          std::int64_t x = a.as_int();
          std::int64_t y = b.as_int();
          std::int64_t r = 0;
          bool overflow = false;
          switch (in.op) {
            case OpCode::kAdd:
              overflow = __builtin_add_overflow(x, y, &r);
              break;
            case OpCode::kSub:
              overflow = __builtin_sub_overflow(x, y, &r);
              break;
            case OpCode::kMul:
              overflow = __builtin_mul_overflow(x, y, &r);
              break;
            case OpCode::kMin:
              r = std::min(x, y);
              break;
            default:
              r = std::max(x, y);
              break;
          }
          if (overflow) return fail("integer overflow");
          stack[sp - 1] = Term::integer(r);
          break;
        }
        double x = a.to_double();
        double y = b.to_double();
        double r = 0;
        switch (in.op) {
          case OpCode::kAdd:
            r = x + y;
            break;
          case OpCode::kSub:
            r = x - y;
            break;
          case OpCode::kMul:
            r = x * y;
            break;
          case OpCode::kDiv:
            if (y == 0.0) return fail("division by zero");
            r = x / y;
            break;
          case OpCode::kMin:
            r = std::min(x, y);
            break;
          case OpCode::kMax:
            r = std::max(x, y);
            break;
          default:
            r = std::pow(x, y);
            break;
        }
        stack[sp - 1] = Term::real(r);
        break;
      }
      case OpCode::kNeg:
      case OpCode::kAbs: {
        Term& a = stack[sp - 1];
        if (const char* e = type_error(a)) return fail(e);
        if (a.is_int()) {
          std::int64_t x = a.as_int();
          if (x == INT64_MIN) return fail("integer overflow");
          a = Term::integer(in.op == OpCode::kNeg ? -x : (x < 0 ? -x : x));
        } else {
          a = Term::real(in.op == OpCode::kNeg ? -a.as_float() : std::fabs(a.as_float()));
        }
        break;
      }
      case OpCode::kSqrt:
      case OpCode::kFloor:
      case OpCode::kCeil: {
        Term& a = stack[sp - 1];
        if (const char* e = type_error(a)) return fail(e);
        double x = a.to_double();
        if (in.op == OpCode::kSqrt && x < 0) return fail("sqrt of a negative number");
        a = Term::real(in.op == OpCode::kSqrt    ? std::sqrt(x)
                       : in.op == OpCode::kFloor ? std::floor(x)
                                                 : std::ceil(x));
        break;
      }
      case OpCode::kHypot2:
      case OpCode::kHypot3: {
        int argc = in.op == OpCode::kHypot2 ? 2 : 3;
        double sum = 0;
        for (int i = 0; i < argc; ++i) {
          const Term& a = stack[sp - argc + i];
          if (const char* e = type_error(a)) return fail(e);
          sum += a.to_double() * a.to_double();
        }
        sp -= argc - 1;
        stack[sp - 1] = Term::real(std::sqrt(sum));
        break;
      }
      case OpCode::kLt:
      case OpCode::kLe:
      case OpCode::kGt:
      case OpCode::kGe: {
        const Term b = stack[--sp];
        const Term a = stack[sp - 1];
        if (a.is_symbol() || b.is_symbol())
          return fail("symbols can only be compared with == or !=");
        int c = compare_numbers(a, b);
        bool r = in.op == OpCode::kLt   ? c < 0
                 : in.op == OpCode::kLe ? c <= 0
                 : in.op == OpCode::kGt ? c > 0
                                        : c >= 0;
        stack[sp - 1] = Term::integer(r ? 1 : 0);
        break;
      }
      case OpCode::kEq:
      case OpCode::kNe: {
        const Term b = stack[--sp];
        const Term a = stack[sp - 1];
        bool eq = numbers_equal(a, b);
        stack[sp - 1] = Term::integer((in.op == OpCode::kEq) == eq ? 1 : 0);
        break;
      }
      case OpCode::kNot:
      case OpCode::kToBool: {
        Term& a = stack[sp - 1];
        if (a.is_symbol()) return fail("a symbol is not a truth value");
        bool t = is_true(a);
        a = Term::integer((in.op == OpCode::kNot) != t ? 1 : 0);
        break;
      }
      case OpCode::kJumpIfFalse:
      case OpCode::kJumpIfTrue: {
        Term& a = stack[sp - 1];
        if (a.is_symbol()) return fail("a symbol is not a truth value");
        bool t = is_true(a);
        if (t == (in.op == OpCode::kJumpIfTrue)) {
          a = Term::integer(t ? 1 : 0);
          pc = in.operand - 1;  // the loop's ++pc lands on operand
        } else {
          --sp;
        }
        break;
      }
      case OpCode::kCall: {
        std::span<const Term> args(stack + sp - in.argc, in.argc);
        try {
          Term r = functions[in.operand](args);
          sp -= in.argc;
          stack[sp++] = r;
        } catch (const std::exception& ex) {
          return fail(function_names[in.operand] + ": " + ex.what());
        }
        break;
      }
    }
  }
  result = stack[0];
  return true;
}

}  // namespace scenekb::engine::internal
