// Shaped tests: the comparisons geometric rules are made of, evaluated without the stack
// machine. `abs(?za - ?zb - 0.05) < 0.01`, `hypot(?xa - ?xb, ?ya - ?yb) < 0.07`, `?z > 0.1` and
// `?a != ?b` are recognised when a rule is compiled and, when the slots they read hold doubles
// (or, for == and !=, any terms), computed directly. The arithmetic is the stack machine's,
// operation for operation in the same order, so the result is bit-identical; anything else
// (an integer slot, a symbol in arithmetic) falls back to the stack machine.
#pragma once

#include <array>
#include <cmath>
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

// Inline: joins evaluate a test per candidate, and most of a test is the call around it.
inline bool ShapedTest::sum(const Chain& chain, const Term* slots, double& out) const {
  auto value = [&](const Operand& o, double& v) {
    if (!o.is_slot) {
      v = o.value;
      return true;
    }
    const Term& t = slots[o.slot];
    if (!t.is_float()) return false;
    v = t.as_float();
    return true;
  };
  double acc = 0;
  if (!value(chain.operands[0], acc)) return false;
  for (std::size_t i = 1; i < chain.count; ++i) {
    double v = 0;
    if (!value(chain.operands[i], v)) return false;
    acc = ((chain.minus >> (i - 1)) & 1U) != 0 ? acc - v : acc + v;
  }
  out = acc;
  return true;
}

inline bool ShapedTest::evaluate(const Term* slots, bool& truth) const {
  if (shape_ == Shape::kEqual || shape_ == Shape::kNotEqual) {
    const Term a = left_is_slot_ ? slots[left_slot_] : left_const_;
    const Term b = right_is_slot_ ? slots[right_slot_] : right_const_;
    bool equal = false;
    if (a.is_number() && b.is_number()) {
      equal = a.is_int() && b.is_int() ? a.as_int() == b.as_int() : a.to_double() == b.to_double();
    } else {
      equal = a == b;
    }
    truth = equal == (shape_ == Shape::kEqual);
    return true;
  }
  double value = 0;
  if (shape_ == Shape::kHypot) {
    double squares = 0;
    for (std::size_t i = 0; i < chain_count_; ++i) {
      double v = 0;
      if (!sum(chains_[i], slots, v)) return false;
      squares += v * v;
    }
    value = std::sqrt(squares);
  } else {
    if (!sum(chains_[0], slots, value)) return false;
    if (shape_ == Shape::kAbs) value = std::fabs(value);
  }
  switch (compare_) {
    case OpCode::kLt:
      truth = value < limit_;
      break;
    case OpCode::kLe:
      truth = value <= limit_;
      break;
    case OpCode::kGt:
      truth = value > limit_;
      break;
    default:
      truth = value >= limit_;
      break;
  }
  return true;
}

}  // namespace scenekb::engine::internal
