// White-box: a shaped test, when it answers, answers exactly what the stack machine does.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "program.h"
#include "scenekb/engine/rule.h"
#include "shaped_test.h"

namespace scenekb::engine::internal {
namespace {

std::vector<Expr> shapes() {
  Expr a = ev("A"), b = ev("B"), c = ev("C"), d = ev("D");
  return {
      Expr::call("abs", {a - b - 0.05}) < 0.01,
      Expr::call("abs", {a - b}) <= 0.05,
      Expr::call("abs", {a}) > 1,
      Expr::call("hypot", {a - b, c - d}) < 0.07,
      Expr::call("hypot", {a - b, c - d, a + 0.5}) >= 0.3,
      a - b + c > 0.25,
      a + 1 < 2,
      not_equal(a, b),
      equal(a, 2),
      equal(a, Constant::symbol("b1")),
  };
}

TEST(ShapedTest, AgreesWithTheStackMachineOnRandomValues) {
  SymbolTable symbols;
  Builtins builtins;
  const std::vector<std::string> names = {"A", "B", "C", "D"};
  SlotLookup slot_of = [&](const std::string& v) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == v) return static_cast<int>(i);
    }
    return -1;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> real(-1.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 9);
  const Term symbol_b1 = Term::symbol(symbols.intern("b1"));
  std::size_t answered = 0;
  for (const Expr& e : shapes()) {
    std::optional<ShapedTest> shaped = ShapedTest::recognise(e, slot_of, symbols);
    ASSERT_TRUE(shaped) << e.to_string();
    Program program = compile(e, slot_of, symbols, builtins, {});
    for (int trial = 0; trial < 2000; ++trial) {
      Term slots[4];
      for (Term& t : slots) {
        const int k = kind(rng);
        // Mostly doubles, on a coarse grid so that boundaries are hit exactly; sometimes an
        // integer, a symbol or NaN.
        t = k < 6   ? Term::real(std::round(real(rng) * 20) / 20)
            : k < 7 ? Term::integer(static_cast<int>(real(rng) * 3))
            : k < 8 ? symbol_b1
            : k < 9 ? Term::real(std::numeric_limits<double>::quiet_NaN())
                    : Term::real(real(rng));
      }
      bool fast = false;
      if (!shaped->evaluate(slots, fast)) continue;  // the stack machine's case
      ++answered;
      Term slow;
      std::string error;
      ASSERT_TRUE(program.evaluate(slots, slow, &error)) << e.to_string() << ": " << error;
      ASSERT_EQ(fast, is_true(slow)) << e.to_string();
    }
  }
  EXPECT_GT(answered, 5000U);  // the fast path did answer most of the time
}

TEST(ShapedTest, OnlyLeftNestedChainsOfSlotsAndConstantsAreShaped) {
  SymbolTable symbols;
  SlotLookup slot_of = [](const std::string& v) { return v == "A" ? 0 : v == "B" ? 1 : -1; };
  EXPECT_FALSE(ShapedTest::recognise(ev("A") - (ev("B") - 1) < 0, slot_of, symbols));
  EXPECT_FALSE(ShapedTest::recognise(ev("A") * 2 < 1, slot_of, symbols));
  EXPECT_FALSE(ShapedTest::recognise(Expr(1) < ev("A"), slot_of, symbols));
  EXPECT_FALSE(ShapedTest::recognise(ev("A") < ev("B"), slot_of, symbols));
  EXPECT_FALSE(ShapedTest::recognise(Expr::call("abs", {ev("Z")}) < 1, slot_of, symbols));
  EXPECT_TRUE(ShapedTest::recognise(Expr::call("abs", {ev("A") - ev("B")}) < 1, slot_of, symbols));
}

}  // namespace
}  // namespace scenekb::engine::internal
