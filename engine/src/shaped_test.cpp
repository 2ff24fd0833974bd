#include "shaped_test.h"

#include <cmath>

namespace scenekb::engine::internal {

namespace {

// A variable, or a numeric constant that a double holds exactly (so integer arithmetic on
// it in the stack machine cannot differ from double arithmetic here).
bool leaf(const Expr& e) {
  if (e.kind() == Expr::Kind::kVariable) return true;
  if (e.kind() != Expr::Kind::kConstant) return false;
  const Constant& c = e.constant_value();
  if (c.is_float()) return true;
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  return c.is_int() && c.int_value() <= kExact && c.int_value() >= -kExact;
}

bool is_binary(const Expr& e, const char* name) {
  return e.kind() == Expr::Kind::kCall && e.name() == name && e.args().size() == 2;
}

// Numeric value of a numeric constant expression leaf.
double constant_value(const Constant& c) {
  return c.is_int() ? static_cast<double>(c.int_value()) : c.float_value();
}

}  // namespace

std::optional<ShapedTest> ShapedTest::recognise(const Expr& test, const SlotLookup& slot_of,
                                                SymbolTable& symbols) {
  if (test.kind() != Expr::Kind::kCall || test.args().size() != 2) return std::nullopt;
  const std::string& op = test.name();
  const Expr& a = test.args()[0];
  const Expr& b = test.args()[1];
  ShapedTest t;
  if (op == "==" || op == "!=") {
    auto side = [&](const Expr& e, bool& is_slot, std::uint32_t& slot, Term& c) {
      if (e.kind() == Expr::Kind::kVariable) {
        const int s = slot_of(e.name());
        if (s < 0) return false;
        is_slot = true;
        slot = static_cast<std::uint32_t>(s);
        return true;
      }
      if (e.kind() != Expr::Kind::kConstant) return false;
      c = to_term(e.constant_value(), symbols);
      return true;
    };
    if (!side(a, t.left_is_slot_, t.left_slot_, t.left_const_) ||
        !side(b, t.right_is_slot_, t.right_slot_, t.right_const_)) {
      return std::nullopt;
    }
    t.shape_ = op == "==" ? Shape::kEqual : Shape::kNotEqual;
    return t;
  }
  OpCode compare = op == "<"    ? OpCode::kLt
                   : op == "<=" ? OpCode::kLe
                   : op == ">"  ? OpCode::kGt
                   : op == ">=" ? OpCode::kGe
                                : OpCode::kConst;
  if (compare == OpCode::kConst) return std::nullopt;
  // The limit must be a numeric constant on the right (the stack machine evaluates the left
  // side first; with a constant right side the order does not matter).
  if (!leaf(b) || b.kind() != Expr::Kind::kConstant) return std::nullopt;
  t.compare_ = compare;
  t.limit_ = constant_value(b.constant_value());
  // A chain `x0 op x1 op x2 ...` nested to the left, as the parser and operators build it.
  auto chain = [&](const Expr& e, Chain& out) {
    const Expr* node = &e;
    std::vector<const Expr*> rights;
    std::vector<bool> minus;
    while (is_binary(*node, "+") || is_binary(*node, "-")) {
      rights.push_back(&node->args()[1]);
      minus.push_back(node->name() == "-");
      node = &node->args()[0];
    }
    rights.push_back(node);  // the first operand
    if (rights.size() > kMaxOperands) return false;
    for (auto it = rights.rbegin(); it != rights.rend(); ++it) {
      const Expr& x = **it;
      if (!leaf(x)) return false;
      Operand& o = out.operands[out.count++];
      if (x.kind() == Expr::Kind::kVariable) {
        const int s = slot_of(x.name());
        if (s < 0) return false;
        o = {true, static_cast<std::uint32_t>(s), 0};
      } else {
        o = {false, 0, constant_value(x.constant_value())};
      }
    }
    for (std::size_t i = 0; i < minus.size(); ++i) {  // minus[] runs right to left
      if (minus[minus.size() - 1 - i]) out.minus |= static_cast<std::uint8_t>(1U << i);
    }
    return true;
  };
  if (a.kind() == Expr::Kind::kCall && a.name() == "abs" && a.args().size() == 1) {
    t.shape_ = Shape::kAbs;
    t.chain_count_ = 1;
    if (!chain(a.args()[0], t.chains_[0])) return std::nullopt;
    return t;
  }
  if (a.kind() == Expr::Kind::kCall && a.name() == "hypot" &&
      (a.args().size() == 2 || a.args().size() == 3)) {
    t.shape_ = Shape::kHypot;
    for (const Expr& term : a.args()) {
      if (!chain(term, t.chains_[t.chain_count_++])) return std::nullopt;
    }
    return t;
  }
  t.shape_ = Shape::kPlain;
  t.chain_count_ = 1;
  if (!chain(a, t.chains_[0])) return std::nullopt;
  return t;
}

}  // namespace scenekb::engine::internal
