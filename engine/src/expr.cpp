#include "scenekb/engine/expr.h"

#include <charconv>
#include <cmath>

#include "scenekb/engine/syntax.h"

namespace scenekb::engine {

Expr Expr::variable(std::string name) { return {Kind::kVariable, std::move(name), {}}; }

Expr Expr::call(std::string function, std::vector<Expr> args) {
  return {Kind::kCall, std::move(function), std::move(args)};
}

namespace {

bool is_infix(const std::string& f) {
  return f == "+" || f == "-" || f == "*" || f == "/" || f == "<" || f == "<=" || f == ">" ||
         f == ">=" || f == "==" || f == "!=" || f == "and" || f == "or";
}

}  // namespace

std::string Constant::to_text() const {
  if (is_symbol()) return quote_symbol(symbol_name());
  if (is_int()) return std::to_string(int_value());
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, float_value());
  std::string s(buf, end);
  if (std::isfinite(float_value()) && s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string Expr::to_string() const {
  switch (kind_) {
    case Kind::kConstant:
      return constant_.to_text();
    case Kind::kVariable:
      return (name_.starts_with("?") ? "" : "?") + name_;
    case Kind::kCall:
      break;
  }
  // Parentheses only where the operators' precedence needs them: `?a - ?b - 0.05`, not
  // `(?a - ?b) - 0.05`; the right operand of an operator of equal strength is wrapped, since
  // the language reads left to right.
  auto operand = [](const Expr& e, int parent, bool right) {
    const bool infix = e.kind_ == Kind::kCall && is_infix(e.name_) && e.args_.size() == 2;
    const int p = infix ? infix_precedence(e.name_) : 7;
    // Comparisons (4) do not chain, so a comparison inside one is wrapped on either side.
    const bool wrap = infix && (p < parent || (p == parent && (right || p == 4)));
    return wrap ? "(" + e.to_string() + ")" : e.to_string();
  };
  if (is_infix(name_) && args_.size() == 2) {
    const int p = infix_precedence(name_);
    return operand(args_[0], p, false) + " " + name_ + " " + operand(args_[1], p, true);
  }
  auto prefix_operand = [](const Expr& e) {
    const bool infix = e.kind_ == Kind::kCall && is_infix(e.name_);
    return infix ? "(" + e.to_string() + ")" : e.to_string();
  };
  if (name_ == "neg" && args_.size() == 1) return "-" + prefix_operand(args_[0]);
  if (name_ == "not" && args_.size() == 1) return "not " + prefix_operand(args_[0]);
  std::string s = name_ + "(";
  for (std::size_t i = 0; i < args_.size(); ++i) s += (i ? ", " : "") + args_[i].to_string();
  return s + ")";
}

Expr operator+(Expr a, Expr b) { return Expr::call("+", {std::move(a), std::move(b)}); }
Expr operator-(Expr a, Expr b) { return Expr::call("-", {std::move(a), std::move(b)}); }
Expr operator*(Expr a, Expr b) { return Expr::call("*", {std::move(a), std::move(b)}); }
Expr operator/(Expr a, Expr b) { return Expr::call("/", {std::move(a), std::move(b)}); }
Expr operator-(Expr a) { return Expr::call("neg", {std::move(a)}); }
Expr operator<(Expr a, Expr b) { return Expr::call("<", {std::move(a), std::move(b)}); }
Expr operator<=(Expr a, Expr b) { return Expr::call("<=", {std::move(a), std::move(b)}); }
Expr operator>(Expr a, Expr b) { return Expr::call(">", {std::move(a), std::move(b)}); }
Expr operator>=(Expr a, Expr b) { return Expr::call(">=", {std::move(a), std::move(b)}); }
Expr operator&&(Expr a, Expr b) { return Expr::call("and", {std::move(a), std::move(b)}); }
Expr operator||(Expr a, Expr b) { return Expr::call("or", {std::move(a), std::move(b)}); }
Expr operator!(Expr a) { return Expr::call("not", {std::move(a)}); }
Expr equal(Expr a, Expr b) { return Expr::call("==", {std::move(a), std::move(b)}); }
Expr not_equal(Expr a, Expr b) { return Expr::call("!=", {std::move(a), std::move(b)}); }

}  // namespace scenekb::engine
