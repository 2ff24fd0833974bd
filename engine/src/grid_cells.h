// GridCells: what turns a hash index into a grid over two numeric arguments. A join that two
// bands bound (`abs(?xa - ?xb) < r` and `abs(?ya - ?yb) < r`) then visits the few cells the
// rectangle covers, so it walks the facts near the point; one ordered index would walk a strip
// as long as the KB is wide, which grows with the KB.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "range_key.h"
#include "scenekb/engine/term.h"

namespace scenekb::engine::internal {

struct GridCells {
  RangeKey x;  // an argument, or a linear form of several
  RangeKey y;
  double x_size = 0;  // a cell's extent, > 0
  double y_size = 0;

  /// The bucket of facts without a cell (a key that is not a number, NaN, or too far out
  /// to number its cell): a grid scan always walks it.
  static constexpr std::uint64_t kElsewhere = 0x6E6F7768657265ULL;

  /// The cell number of `v`, if it has one.
  static bool cell(double v, double size, std::int64_t& out) {
    const double c = std::floor(v / size);
    if (!(std::fabs(c) < 0x1p52)) return false;  // also NaN and infinities
    out = static_cast<std::int64_t>(c);
    return true;
  }

  /// The bucket key of cell (i, j). Keys may collide (a scan then walks more facts, never
  /// fewer, and visits each bucket once).
  static std::uint64_t key(std::int64_t i, std::int64_t j) {
    auto mix = [](std::uint64_t z) {  // splitmix64's finaliser
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      return z ^ (z >> 31);
    };
    return mix(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL ^
               mix(static_cast<std::uint64_t>(j)));
  }

  [[nodiscard]] std::uint64_t key(std::span<const Term> args) const {
    double xv = 0;
    double yv = 0;
    double size = 0;
    std::int64_t i = 0;
    std::int64_t j = 0;
    if (!x.of(args, xv, size) || !y.of(args, yv, size) || !cell(xv, x_size, i) ||
        !cell(yv, y_size, j)) {
      return kElsewhere;
    }
    return key(i, j);
  }

  bool operator==(const GridCells&) const = default;
};

}  // namespace scenekb::engine::internal
