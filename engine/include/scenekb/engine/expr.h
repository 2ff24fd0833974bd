// Expressions used in rule tests, assignments and update actions.
#pragma once

#include <string>
#include <vector>

#include "scenekb/engine/source_location.h"
#include "scenekb/engine/value.h"

namespace scenekb::engine {

/// An expression tree over constants, rule variables and calls of built-in functions. Operators
/// are calls too: `a + b` is `call("+", {a, b})`. The built-in names are listed in builtins.h;
/// functions registered with `Engine::builtins()` are called the same way.
///
///     Expr gap = Expr::call("abs", {Expr::variable("Z1") - Expr::variable("Z2") - 0.05});
///     Expr on_test = gap < 0.01;
class Expr {
 public:
  enum class Kind { kConstant, kVariable, kCall };

  Expr(Constant c) : kind_(Kind::kConstant), constant_(std::move(c)) {}  // NOLINT: literal-like
  Expr(double v) : Expr(Constant(v)) {}  // NOLINT(google-explicit-constructor)
  Expr(int v) : Expr(Constant(v)) {}     // NOLINT(google-explicit-constructor)

  static Expr constant(Constant c) { return {std::move(c)}; }
  static Expr variable(std::string name);
  static Expr call(std::string function, std::vector<Expr> args);

  [[nodiscard]] Kind kind() const { return kind_; }
  /// @pre kind() == kConstant
  [[nodiscard]] const Constant& constant_value() const { return constant_; }
  /// The variable name (kVariable) or the function name (kCall).
  [[nodiscard]] const std::string& name() const { return name_; }
  /// @pre kind() == kCall
  [[nodiscard]] const std::vector<Expr>& args() const { return args_; }

  /// Where the expression was written, if a loader knows.
  SourceLocation location;

  /// The expression in the rule language's infix syntax, variables as `?name`.
  [[nodiscard]] std::string to_string() const;

 private:
  Expr(Kind kind, std::string name, std::vector<Expr> args)
      : kind_(kind), constant_(0), name_(std::move(name)), args_(std::move(args)) {}

  Kind kind_;
  Constant constant_;
  std::string name_;
  std::vector<Expr> args_;
};

Expr operator+(Expr a, Expr b);
Expr operator-(Expr a, Expr b);
Expr operator*(Expr a, Expr b);
Expr operator/(Expr a, Expr b);
Expr operator-(Expr a);
Expr operator<(Expr a, Expr b);
Expr operator<=(Expr a, Expr b);
Expr operator>(Expr a, Expr b);
Expr operator>=(Expr a, Expr b);
Expr operator&&(Expr a, Expr b);
Expr operator||(Expr a, Expr b);
Expr operator!(Expr a);
/// Equality and inequality are named functions because `==` on Expr builds no tree.
Expr equal(Expr a, Expr b);
Expr not_equal(Expr a, Expr b);

}  // namespace scenekb::engine
