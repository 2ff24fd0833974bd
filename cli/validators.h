// The checks of the `scenekb` command line's values, as CLI11 validators: each refuses a
// value with a message that quotes it (briefly), so that a wrong command line is a usage
// error naming what was wrong.
#pragma once

#include <CLI/CLI.hpp>

namespace scenekb::cli {

/// A number, finite, and all of the text ("525abc", "nan" and "inf" are refused).
extern const CLI::Validator kFiniteNumber;
/// The same, above 0.
extern const CLI::Validator kPositiveNumber;
/// The same, within 0..1.
extern const CLI::Validator kUnitInterval;
/// A path that is not empty.
extern const CLI::Validator kNotEmpty;
/// A count such as a limit: digits only, at least 1.
extern const CLI::Validator kPositiveCount;

}  // namespace scenekb::cli
