// The item parser: patterns, tests, lets and actions, with positions inside the YAML scalar.
#include <gtest/gtest.h>

#include "syntax.h"

namespace scenekb::rules::internal {
namespace {

Text at(std::string s, int line = 3, int column = 9) {
  return {std::move(s), {"r.yaml", line, column}, true, {}};
}

TEST(ParserTest, APatternParsesAsACallWithItsArguments) {
  std::vector<SyntaxError> errors;
  auto c = parse_condition(at("pose(?b, _, _, ?z)"), errors);
  ASSERT_TRUE(c);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(c->kind, Condition::Kind::kTest);  // classified as a pattern later, by name
  ASSERT_EQ(c->node.kind, Node::Kind::kCall);
  EXPECT_EQ(c->node.name, "pose");
  ASSERT_EQ(c->node.args.size(), 4U);
  EXPECT_EQ(c->node.args[0].kind, Node::Kind::kVariable);
  EXPECT_EQ(c->node.args[1].kind, Node::Kind::kWildcard);
  EXPECT_EQ(c->node.args[3].location.column, 9 + 15);
}

TEST(ParserTest, NotBeforeAPatternMakesANegatedCondition) {
  std::vector<SyntaxError> errors;
  auto c = parse_condition(at("not on(_, ?b)"), errors);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, Condition::Kind::kNegated);
  EXPECT_EQ(c->node.name, "on");
}

TEST(ParserTest, ArithmeticFollowsTheUsualPrecedence) {
  std::vector<SyntaxError> errors;
  auto n = parse_expression(at("abs(?a - ?b - 0.05) < $tol and ?a != ?b or 1 + 2 * 3 > 6"), errors);
  ASSERT_TRUE(n) << errors[0].message;
  EXPECT_EQ(to_text(*n), "abs(?a - ?b - 0.05) < $tol and ?a != ?b or 1 + 2 * 3 > 6");
  EXPECT_EQ(n->name, "or");
  EXPECT_EQ(n->args[0].name, "and");
}

TEST(ParserTest, ParenthesesThatChangeTheMeaningAreKeptWhenPrinted) {
  std::vector<SyntaxError> errors;
  auto n = parse_expression(at("(1 + 2) * 3 - (4 - 5)"), errors);
  ASSERT_TRUE(n);
  EXPECT_EQ(to_text(*n), "(1 + 2) * 3 - (4 - 5)");
}

TEST(ParserTest, LetBindsAVariableToAnExpression) {
  std::vector<SyntaxError> errors;
  auto c = parse_condition(at("let ?h = ?top - ?bottom"), errors);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, Condition::Kind::kLet);
  EXPECT_EQ(c->variable, "h");
  EXPECT_EQ(c->variable_location.column, 13);
}

TEST(ParserTest, AttributeActionsParseTheirOperatorAndValue) {
  std::vector<SyntaxError> errors;
  auto add = parse_action(at("confidence(?o) += $gain"), errors);
  ASSERT_TRUE(add);
  EXPECT_EQ(add->kind, ActionSyntax::Kind::kAdd);
  EXPECT_EQ(add->target.name, "confidence");
  auto clamp = parse_action(at("clamp confidence(?o) between 0 and $max"), errors);
  ASSERT_TRUE(clamp);
  EXPECT_EQ(clamp->kind, ActionSyntax::Kind::kClamp);
  EXPECT_EQ(to_text(clamp->high), "$max");
  auto forget = parse_action(at("forget pose(?o, _, _, _)"), errors);
  ASSERT_TRUE(forget);
  EXPECT_EQ(forget->kind, ActionSyntax::Kind::kForget);
  EXPECT_TRUE(errors.empty());
}

TEST(ParserTest, ASyntaxErrorPointsAtTheOffendingToken) {
  std::vector<SyntaxError> errors;
  EXPECT_FALSE(parse_condition(at("on(?a ?b)"), errors));
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].location.column, 9 + 6);
  EXPECT_NE(errors[0].message.find("expected ',' or ')'"), std::string::npos);
}

TEST(ParserTest, ASingleEqualsSignInATestSuggestsDoubleEquals) {
  std::vector<SyntaxError> errors;
  EXPECT_FALSE(parse_condition(at("?a = ?b"), errors));
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_NE(errors[0].message.find("'=='"), std::string::npos);
}

TEST(ParserTest, PositionsInAnInexactScalarFallBackToItsStart) {
  std::vector<SyntaxError> errors;
  Text t{"on(?a ?b)", {"r.yaml", 4, 5}, false, {}};
  EXPECT_FALSE(parse_condition(t, errors));
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].location.column, 5);
}

TEST(ParserTest, NegativeNumbersAreConstantsNotNegations) {
  std::vector<SyntaxError> errors;
  auto n = parse_expression(at("-0.5"), errors);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->kind, Node::Kind::kFloat);
  EXPECT_DOUBLE_EQ(n->float_value, -0.5);
}

}  // namespace
}  // namespace scenekb::rules::internal
