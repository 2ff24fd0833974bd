#include "program.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "scenekb/engine/engine.h"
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
    CoreFunction{"sin", 1, OpCode::kSin},       CoreFunction{"cos", 1, OpCode::kCos},
    CoreFunction{"atan2", 2, OpCode::kAtan2},
};

class Compiler {
 public:
  Compiler(const SlotLookup& slot_of, SymbolTable& symbols, const Builtins& builtins,
           const SourceLocation& fallback)
      : slot_of_(slot_of), symbols_(symbols), builtins_(builtins), fallback_(fallback) {}

  Program run(const Expr& e) {
    program_.symbols = &symbols_;
    emit(e);
    return std::move(program_);
  }

 private:
  [[noreturn]] void fail(const Expr& e, const std::string& message) const {
    throw RuleError(message, e.location.known() ? e.location : fallback_);
  }

  static bool is_push(const Instruction& i) {
    return i.op == OpCode::kConst || i.op == OpCode::kSlot;
  }

  // Lets a unary or binary operation read trailing slot and constant arguments directly instead
  // of through pushes: `?a - ?b` becomes one instruction. Only trailing pushes are folded, so no
  // instruction moves and jump targets stay valid.
  // Returns how many operands it folded.
  int fold_operands(Instruction& in, const std::vector<bool>& simple) {
    auto take = [&](Source& source, std::uint32_t& index) {
      const Instruction& last = program_.code.back();
      source = last.op == OpCode::kConst ? Source::kConst : Source::kSlot;
      index = last.operand;
      program_.code.pop_back();
      --depth_;
    };
    if (simple.size() == 1) {
      if (!simple[0]) return 0;
      take(in.a, in.a_index);
      return 1;
    }
    if (!simple[1]) return 0;
    take(in.b, in.b_index);
    if (!simple[0]) return 1;
    take(in.a, in.a_index);
    return 2;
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
    // The instruction keeps its argument count in 16 bits; no function takes this many.
    if (e.args().size() > static_cast<std::size_t>(Engine::kMaxArity)) {
      fail(e, "'" + name + "' is called with " + std::to_string(e.args().size()) +
                  " arguments; a call has at most " + std::to_string(Engine::kMaxArity));
    }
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
        push({OpCode::kToBool, 1, 0}, 0);
        program_.code[jump].operand = static_cast<std::uint32_t>(program_.code.size());
        return;
      }
      std::vector<bool> simple;  // argument compiled to a single push of a slot or constant
      for (const Expr& a : e.args()) {
        const std::size_t start = program_.code.size();
        emit(a);
        simple.push_back(program_.code.size() == start + 1 && is_push(program_.code[start]));
      }
      OpCode op = core->op;
      if (op == OpCode::kHypot2 && argc == 3) op = OpCode::kHypot3;
      Instruction in{op, static_cast<std::uint16_t>(argc), 0};
      int folded = 0;
      if (argc <= 2 && op != OpCode::kHypot2) folded = fold_operands(in, simple);
      push(in, 1 - (argc - folded));
      return;
    }
    const Builtins::Entry* entry = builtins_.find(name, argc);
    if (entry == nullptr) {
      const Builtins::Entry* any = builtins_.find(name);
      if (any == nullptr) fail(e, "unknown function '" + name + "'");
      std::string arities;
      for (const Builtins::Entry* f : builtins_.forms(name)) {
        arities += (arities.empty() ? "" : " or ") + std::to_string(f->arity);
      }
      fail(e, "'" + name + "' takes " + arities + " argument(s), got " + std::to_string(argc));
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
  SourceLocation fallback_;  // a copy, as the planner's: callers may pass a temporary
  Program program_;
  int depth_ = 0;
};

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

}  // namespace scenekb::engine::internal
