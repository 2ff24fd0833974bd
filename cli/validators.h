// The checks of the `scenekb` command line's values, as CLI11 validators: that a value is of
// its kind (a finite number, a count, a path), with a message that quotes it (briefly). What
// range a value must be in is its options struct's to say (option_flags.h); only values no
// struct holds (a step of the stream) are checked here for more.
#pragma once

#include <CLI/CLI.hpp>

namespace scenekb::cli {

/// A number, finite, and all of the text ("525abc", "nan" and "inf" are refused).
extern const CLI::Validator kFiniteNumber;
/// A path that is not empty.
extern const CLI::Validator kNotEmpty;
/// A count such as a limit: digits only.
extern const CLI::Validator kCount;
/// A count of at least 1: a line of a stream, say.
extern const CLI::Validator kPositiveCount;

}  // namespace scenekb::cli
