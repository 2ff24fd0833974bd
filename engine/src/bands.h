// Band analysis: bounds that a test implies on what a scan binds, so that the scan can walk an
// ordered index range instead of every fact. The test is read as written, by interval
// reasoning over its expression tree:
//
//   abs(?xa - ?xb) < 0.05                      ?xa - 0.05 <= ?xb <= ?xa + 0.05
//   (?xa - ?xb) * (?xa - ?xb) + (?ya - ?yb) * (?ya - ?yb) < 0.0049
//                                              ?xb and ?yb each within ?x/ya +- 0.07
//   max(abs(?xa - ?xb), abs(?ya - ?yb)) < r    both, within r
//   abs(?za - (?zb + ?hb)) < 0.01              ?za - 0.01 <= ?zb + ?hb <= ?za + 0.01
//   ?xb > ?xa - r  (another test: ?xb < ?xa + r)   one side each; the planner joins them
//
// A bound is on a *key*: a linear form, with constant coefficients, of the variables the scan
// binds (`?zb + ?hb` above), bounded by expressions over variables known before it. Only what
// follows from the test is returned; an empty result means no band, and `explain_no_band`
// says why.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenekb/engine/expr.h"
#include "scenekb/engine/term.h"

namespace scenekb::engine::internal {

/// `sum(coefficient * variable)`, variables sorted by name, the first coefficient 1: each
/// quantity has one way to be written, so two tests bounding it find each other.
struct LinearKey {
  std::vector<std::pair<std::string, double>> terms;
  [[nodiscard]] bool single() const { return terms.size() == 1; }
  bool operator==(const LinearKey&) const = default;
  [[nodiscard]] std::string to_string() const;
};

/// `lower <= key <= upper` whenever the test is true (either side may be open). Bands are
/// closed: a strict test gives the same band, and the test itself still runs.
struct BandSpec {
  LinearKey key;
  std::optional<Expr> lower;
  std::optional<Expr> upper;
};

using VariableFilter = std::function<bool(const std::string&)>;

/// Bounds on keys over variables for which `fresh` is true (those the scan binds), as
/// expressions over variables for which `known` is true (bound before it).
std::vector<BandSpec> extract_bands(const Expr& test, const VariableFilter& fresh,
                                    const VariableFilter& known);

/// Why `test` bounds nothing the scan binds, in a phrase (`check --plan`): it reads a variable
/// bound later, or its shape gives no bound (a disjunction, `abs(..) > r`, a non-linear use).
std::string explain_no_band(const Expr& test, const VariableFilter& fresh,
                            const VariableFilter& known);

/// A bound as a person reads it: `?xa - 0.05` (a linear form, simplified), else as written.
std::string bound_text(const Expr& bound);

/// A number as plans show it, to 15 significant digits.
std::string plan_number(double v);

/// The sum of the magnitudes of what `bound` adds (`?xa - abs(?ha)` gives `abs(?xa) +
/// abs(abs(?ha))`): a bound that is not a linear form rounds relative to it, and its band's
/// margin must too.
Expr magnitude(const Expr& bound);

/// `constant + sum(coefficient * slot)`: how a band's bound or a computed key is evaluated in
/// the join loop. Bounds are widened before use, so evaluating in another order than the test
/// does is harmless.
struct LinearForm {
  double constant = 0;
  std::vector<std::pair<std::uint32_t, double>> terms;  // slot, coefficient

  /// The linear form of `e` (sums, differences, negation, products with and division by a
  /// constant), if any.
  static std::optional<LinearForm> of(const Expr& e,
                                      const std::function<int(const std::string&)>& slot_of);
  /// False if a slot does not hold a number. `size`, if given, is the sum of the absolute
  /// values added, which bounds the rounding error of `out`.
  bool evaluate(const Term* slots, double& out, double* size = nullptr) const {
    double v = constant;
    double s = std::fabs(constant);
    for (const auto& [slot, coefficient] : terms) {
      if (!slots[slot].is_number()) return false;
      const double term = coefficient * slots[slot].to_double();
      v += term;
      s += std::fabs(term);
    }
    out = v;
    if (size != nullptr) *size = s;
    return true;
  }
};

}  // namespace scenekb::engine::internal
