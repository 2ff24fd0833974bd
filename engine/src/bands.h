// Band analysis: bounds on a variable implied by a test, so that a join can scan an ordered
// index range instead of every fact. `abs(?xa - ?xb) < 0.05` with ?xa known bounds ?xb to
// (?xa - 0.05, ?xa + 0.05); `hypot(?dx, ?dy) < d` bounds each term; `and` combines.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scenekb/engine/expr.h"
#include "scenekb/engine/term.h"

namespace scenekb::engine::internal {

/// `lower <= variable <= upper` whenever the test is true (either side may be open).
struct BandSpec {
  std::optional<Expr> lower;
  std::optional<Expr> upper;
};

/// `constant + sum(coefficient * slot)`: how a band's bound is computed in the join loop. Bounds
/// are widened before use, so evaluating in another order than the test does is harmless.
struct LinearForm {
  double constant = 0;
  std::vector<std::pair<std::uint32_t, double>> terms;  // slot, coefficient

  /// The linear form of `e` (sums, differences, negation, products with a constant), if any.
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

/// Bounds on `variable` implied by `test`, as expressions over variables for which `known`
/// is true. Only what can be shown is returned: an empty result means no band.
std::vector<BandSpec> extract_bands(const Expr& test, const std::string& variable,
                                    const std::function<bool(const std::string&)>& known);

}  // namespace scenekb::engine::internal
