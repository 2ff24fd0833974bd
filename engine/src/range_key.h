// RangeKey: what a range index or a grid orders facts by, one argument or a linear form of
// several (`z + height`).
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "scenekb/engine/term.h"

namespace scenekb::engine::internal {

/// What a range index orders facts by: `sum(coefficient * argument)`.
struct RangeKey {
  std::vector<std::pair<std::uint32_t, double>> terms;  // argument, coefficient

  static RangeKey argument(std::uint32_t arg) { return {{{arg, 1.0}}}; }
  /// The argument, if the key is one argument as it is.
  [[nodiscard]] bool is_argument() const { return terms.size() == 1 && terms[0].second == 1; }

  /// The key of a fact, false if it has none (an argument that is not a number, a NaN sum).
  /// `size` is the sum of the absolute values added (0 for one argument, which is exact): it
  /// bounds the key's rounding error, which a band must cover.
  bool of(std::span<const Term> args, double& key, double& size) const {
    if (is_argument()) {
      const Term& t = args[terms[0].first];
      if (!t.is_number()) return false;
      key = t.to_double();
      size = 0;
      return key == key;  // not NaN, which has no place in an order
    }
    double v = 0;
    double s = 0;
    for (const auto& [arg, k] : terms) {
      if (!args[arg].is_number()) return false;
      const double term = k * args[arg].to_double();
      v += term;
      s += std::fabs(term);
    }
    key = v;
    size = s;
    return v == v;
  }

  bool operator==(const RangeKey&) const = default;
};

}  // namespace scenekb::engine::internal
