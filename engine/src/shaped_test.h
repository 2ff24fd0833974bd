// Shaped tests: the comparisons geometric rules are made of, evaluated without the stack
// machine. `abs(?za - ?zb - 0.05) < 0.01`, `hypot(?xa - ?xb, ?ya - ?yb) < 0.07`, `?z > 0.1` and
// `?a != ?b` are recognised when a rule is compiled and, when the slots they read hold doubles
// (or, for == and !=, any terms), computed directly. The arithmetic is the stack machine's,
// operation for operation in the same order, so the result is bit-identical; anything else
// (an integer slot, a symbol in arithmetic) falls back to the stack machine.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "program.h"
#include "scenekb/engine/expr.h"

namespace scenekb::engine::internal {

class ShapedTest {
 public:
  /// The shaped form of `test`, if it has one. `slot_of` maps variables to slots; `symbols`
  /// interns constants (== and != may compare with a symbol).
  static std::optional<ShapedTest> recognise(const Expr& test, const SlotLookup& slot_of,
                                             SymbolTable& symbols);

  /// Sets *truth and returns true, or returns false if the slots' kinds need the stack machine.
  bool evaluate(const Term* slots, bool& truth) const;

 private:
  // A left-to-right chain `x0 op1 x1 op2 x2 ...` of up to kMaxOperands slots and constants
  // with + and -. Fixed-size, so evaluating one touches no heap.
  static constexpr std::size_t kMaxOperands = 4;
  struct Operand {
    bool is_slot = false;
    std::uint32_t slot = 0;
    double value = 0;
  };
  struct Chain {
    std::array<Operand, kMaxOperands> operands;
    std::uint8_t count = 0;
    std::uint8_t minus = 0;  // bit i: operand i+1 is subtracted
  };
  enum class Shape : std::uint8_t { kPlain, kAbs, kHypot, kEqual, kNotEqual };

  bool sum(const Chain& chain, const Term* slots, double& out) const;

  Shape shape_ = Shape::kPlain;
  OpCode compare_ = OpCode::kLt;  // kLt, kLe, kGt, kGe: `value compare limit`
  std::array<Chain, 3> chains_;   // one, or 2-3 for hypot
  std::uint8_t chain_count_ = 0;
  double limit_ = 0;
  // kEqual, kNotEqual: two terms, each a slot or a constant.
  bool left_is_slot_ = false;
  bool right_is_slot_ = false;
  std::uint32_t left_slot_ = 0;
  std::uint32_t right_slot_ = 0;
  Term left_const_;
  Term right_const_;
};

}  // namespace scenekb::engine::internal
