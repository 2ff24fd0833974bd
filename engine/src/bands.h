// Band analysis: bounds on a variable implied by a test, so that a join can scan an ordered
// index range instead of every fact. `abs(?xa - ?xb) < 0.05` with ?xa known bounds ?xb to
// (?xa - 0.05, ?xa + 0.05); `hypot(?dx, ?dy) < d` bounds each term; `and` combines.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scenekb/engine/expr.h"

namespace scenekb::engine::internal {

/// `lower <= variable <= upper` whenever the test is true (either side may be open).
struct BandSpec {
  std::optional<Expr> lower;
  std::optional<Expr> upper;
};

/// Bounds on `variable` implied by `test`, as expressions over variables for which `known`
/// is true. Only what can be shown is returned: an empty result means no band.
std::vector<BandSpec> extract_bands(const Expr& test, const std::string& variable,
                                    const std::function<bool(const std::string&)>& known);

}  // namespace scenekb::engine::internal
