// How many facts a scan is expected to walk, read from the KB as it is when a plan is made.
// The join planner joins the cheapest pattern next, so a rule's join order follows the data
// (an empty `remembered(?c)` before a `type(?c, ?t)` that every object has) instead of only the
// count of known arguments, which cannot tell a key that picks one fact from one that picks
// them all. Plans are made again when the sizes they were made for drift (replan.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "scenekb/engine/term.h"

namespace scenekb::engine::internal {

class EngineImpl;

/// What a scan knows before it runs: the pattern's predicate, which arguments are known
/// (bit i: argument i), and, when every known argument is a constant, their values (the
/// positions outside `known` are ignored), so that the very bucket can be measured.
struct ScanShape {
  std::string_view predicate;
  int arity = 0;
  std::uint64_t known = 0;
  std::optional<std::span<const Term>> constant_args;
  bool banded = false;  // no known argument, but a test bounds one it binds (bands.h)
};

/// A band is assumed to keep this fraction of its predicate. Nothing can be measured before
/// the band's bounds are known at run time, so this only ranks a band against a full scan
/// (much better) and against a key that selects most facts (better).
inline constexpr double kBandFraction = 1.0 / 8;

/// The estimated number of facts the scan walks: 0 for a predicate that has no fact.
double estimated_scan_rows(const EngineImpl& engine, const ScanShape& scan);

}  // namespace scenekb::engine::internal
