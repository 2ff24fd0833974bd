// Rule expressions: arithmetic, comparison, logic and their errors, through the engine.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenekb/engine/engine.h"

namespace scenekb::engine {
namespace {

using ::testing::HasSubstr;

// Evaluates `expr` over v(X) by deriving result(X, R) with R = expr.
class ExpressionTest : public ::testing::Test {
 protected:
  std::string eval(Expr expr, const std::string& x = "2") {
    Engine engine;
    engine.add_rule(RuleBuilder("eval")
                        .when("v", {var("X")})
                        .let("R", std::move(expr))
                        .then("result", {var("R")}));
    engine.assert_fact(engine.parse_atom("v(" + x + ")"));
    auto results = engine.facts(*engine.find_predicate("result"));
    if (!engine.runtime_issues().empty()) return "error: " + engine.runtime_issues()[0].message;
    if (results.size() != 1) return "none";
    return engine.format(engine.atom(results[0]));
  }
};

TEST_F(ExpressionTest, IntegerArithmeticStaysInteger) {
  EXPECT_EQ(eval(ev("X") + 3), "result(5)");
  EXPECT_EQ(eval(ev("X") * ev("X") - 1), "result(3)");
  EXPECT_EQ(eval(-ev("X")), "result(-2)");
}

TEST_F(ExpressionTest, DivisionAndMixedArithmeticGiveDoubles) {
  EXPECT_EQ(eval(ev("X") / 4), "result(0.5)");
  EXPECT_EQ(eval(ev("X") + 0.5), "result(2.5)");
}

TEST_F(ExpressionTest, ComparisonsYieldZeroOrOne) {
  EXPECT_EQ(eval(ev("X") < 3), "result(1)");
  EXPECT_EQ(eval(ev("X") >= 3), "result(0)");
  EXPECT_EQ(eval(equal(ev("X"), 2.0)), "result(1)");  // numbers compare by value
}

TEST_F(ExpressionTest, LogicShortCircuits) {
  // The right side would divide by zero; `and` never evaluates it.
  EXPECT_EQ(eval(not_equal(ev("X"), 2) && (ev("X") / 0 > 1)), "result(0)");
  EXPECT_EQ(eval(equal(ev("X"), 2) || (ev("X") / 0 > 1)), "result(1)");
  EXPECT_EQ(eval(!(ev("X") < 1)), "result(1)");
}

TEST_F(ExpressionTest, MathFunctions) {
  EXPECT_EQ(eval(Expr::call("abs", {ev("X") - 5})), "result(3)");
  EXPECT_EQ(eval(Expr::call("hypot", {3, 4})), "result(5.0)");
  EXPECT_EQ(eval(Expr::call("hypot", {ev("X"), 3, 6})), "result(7.0)");
  EXPECT_EQ(eval(Expr::call("min", {ev("X"), 1})), "result(1)");
  EXPECT_EQ(eval(Expr::call("max", {ev("X"), 1.5})), "result(2.0)");
  EXPECT_EQ(eval(Expr::call("sqrt", {ev("X") * 8})), "result(4.0)");
  EXPECT_EQ(eval(Expr::call("floor", {ev("X") / 3})), "result(0.0)");
  EXPECT_EQ(eval(Expr::call("pow", {ev("X"), 3})), "result(8.0)");
}

TEST_F(ExpressionTest, TrigonometryIsInRadians) {
  EXPECT_EQ(eval(Expr::call("sin", {ev("X") - 2})), "result(0.0)");
  EXPECT_EQ(eval(Expr::call("cos", {ev("X") - 2})), "result(1.0)");
  EXPECT_EQ(eval(Expr::call("atan2", {ev("X") - 2, 1})), "result(0.0)");
  EXPECT_THAT(eval(Expr::call("sin", {ev("X")}), "b1"), HasSubstr("a symbol where a number"));
  // atan2(y, x), as C's: a quarter turn for (2, 0), half a turn for (0, -2).
  Engine e;
  e.add_rule(RuleBuilder("angles")
                 .when("v", {var("Y"), var("X")})
                 .let("A", Expr::call("atan2", {ev("Y"), ev("X")}))
                 .then("angle", {var("Y"), var("X"), var("A")}));
  e.assert_fact(e.parse_atom("v(2, 0)"));
  e.assert_fact(e.parse_atom("v(0, -2)"));
  EXPECT_TRUE(e.holds(e.parse_atom("angle(2, 0, 1.5707963267948966)")));
  EXPECT_TRUE(e.holds(e.parse_atom("angle(0, -2, 3.141592653589793)")));
}

TEST_F(ExpressionTest, SymbolsAreOrderedBySpelling) {
  // Interned in the opposite order of their spelling: the order is not the interning order.
  Engine e;
  e.add_rule(RuleBuilder("first")
                 .when("pair", {var("A"), var("B")})
                 .test(ev("A") < ev("B"))
                 .then("first", {var("A"), var("B")}));
  e.assert_fact(e.parse_atom("pair(obj9, obj10)"));
  e.assert_fact(e.parse_atom("pair(obj10, obj9)"));
  e.assert_fact(e.parse_atom("pair(b, b)"));
  EXPECT_FALSE(e.holds(e.parse_atom("first(obj9, obj10)")));  // '9' > '1': by bytes
  EXPECT_TRUE(e.holds(e.parse_atom("first(obj10, obj9)")));
  EXPECT_FALSE(e.holds(e.parse_atom("first(b, b)")));
  EXPECT_TRUE(e.runtime_issues().empty());
}

TEST_F(ExpressionTest, ErrorsAreReportedNotSilent) {
  EXPECT_THAT(eval(ev("X") / 0), HasSubstr("division by zero"));
  EXPECT_THAT(eval(Expr::call("sqrt", {-ev("X")})), HasSubstr("sqrt of a negative number"));
  EXPECT_THAT(eval(ev("X") + 1, "b1"), HasSubstr("a symbol where a number is needed"));
  EXPECT_THAT(eval(ev("X") < 1, "b1"), HasSubstr("a symbol and a number have no order"));
  EXPECT_THAT(eval(ev("X") + 1, "9223372036854775807"), HasSubstr("integer overflow"));
}

TEST(ExpressionCompile, WrongArityIsRejected) {
  Engine engine;
  EXPECT_THROW(engine.add_rule(RuleBuilder("r")
                                   .when("v", {var("X")})
                                   .test(Expr::call("abs", {ev("X"), 1}))
                                   .then("w", {var("X")})),
               RuleError);
  EXPECT_THROW(engine.add_rule(RuleBuilder("r")
                                   .when("v", {var("X")})
                                   .test(Expr::call("hypot", {ev("X")}))
                                   .then("w", {var("X")})),
               RuleError);
}

TEST(ExpressionCompile, CoreBuiltinsCannotBeRedefined) {
  Engine engine;
  EXPECT_THROW(engine.builtins().add("abs", 1, [](std::span<const Term> a) { return a[0]; }),
               std::invalid_argument);
}

TEST(ExpressionText, PrintsInfixWithTheParenthesesPrecedenceNeedsOnly) {
  EXPECT_EQ(Expr::call("abs", {ev("Z1") - ev("Z2") - 0.05}).to_string(), "abs(?Z1 - ?Z2 - 0.05)");
  EXPECT_EQ((ev("A") - (ev("B") - ev("C"))).to_string(), "?A - (?B - ?C)");
  EXPECT_EQ(((ev("A") + ev("B")) * ev("C")).to_string(), "(?A + ?B) * ?C");
  EXPECT_EQ((ev("A") < 1 && !(ev("B") > 2)).to_string(), "?A < 1 and not (?B > 2)");
  EXPECT_EQ(((ev("A") || ev("B")) && ev("C")).to_string(), "(?A or ?B) and ?C");
  // Comparisons do not chain in the language, so a comparison of comparisons keeps both.
  EXPECT_EQ(equal(ev("A") < 1, ev("B") < 2).to_string(), "(?A < 1) == (?B < 2)");
  EXPECT_EQ(equal(ev("S"), Expr(sym("a b"))).to_string(), "?S == 'a b'");
}

}  // namespace
}  // namespace scenekb::engine
