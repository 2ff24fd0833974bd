// Constants as written in rules: plain data, independent of any engine's symbol table.
#pragma once

#include <cstdint>
#include <string>
#include <variant>

namespace scenekb::engine {

/// A constant in a rule: a symbol (by name), an integer or a double. Rules hold constants as
/// values rather than Terms so that a rule can be built before, and added to, any engine; the
/// engine interns symbol names when the rule is added.
class Constant {
 public:
  Constant(std::int64_t v) : value_(v) {}       // NOLINT(google-explicit-constructor): literal-like
  Constant(int v) : value_(std::int64_t{v}) {}  // NOLINT(google-explicit-constructor)
  Constant(double v) : value_(v) {}             // NOLINT(google-explicit-constructor)
  static Constant symbol(std::string name) { return Constant(std::move(name)); }

  [[nodiscard]] bool is_symbol() const { return std::holds_alternative<std::string>(value_); }
  [[nodiscard]] bool is_int() const { return std::holds_alternative<std::int64_t>(value_); }
  [[nodiscard]] bool is_float() const { return std::holds_alternative<double>(value_); }
  [[nodiscard]] const std::string& symbol_name() const { return std::get<std::string>(value_); }
  [[nodiscard]] std::int64_t int_value() const { return std::get<std::int64_t>(value_); }
  [[nodiscard]] double float_value() const { return std::get<double>(value_); }

  friend bool operator==(const Constant&, const Constant&) = default;
  /// Symbols before integers before doubles, each by its own order: a total order for
  /// sorting (NaN aside).
  friend bool operator<(const Constant& a, const Constant& b) { return a.value_ < b.value_; }

  /// As the rule language writes it: a symbol bare or quoted (syntax.h), a number so that it
  /// reads back as itself (a double always with a '.' or an exponent).
  [[nodiscard]] std::string to_text() const;

 private:
  explicit Constant(std::string name) : value_(std::move(name)) {}
  std::variant<std::string, std::int64_t, double> value_;
};

}  // namespace scenekb::engine
