// What the commands that write files (perceive's --annotate, run's --record and --out) check
// before any work is done: that an output is not one of the inputs, under any spelling, and
// that it can be a file where it is named.
#pragma once

#include <string>

namespace scenekb::cli {

/// Whether writing `output` would overwrite `input`: the same file (through links, or two
/// spellings of one path), or the same path when neither exists yet. False if either is
/// empty.
[[nodiscard]] bool same_file(const std::string& output, const std::string& input);

/// Why `output` cannot be written as a file, or empty: a directory, or a file in a directory
/// that does not exist or is not one. Whether the directory lets us write is left to the
/// writing, which says so. Empty for an empty path (no output asked for).
[[nodiscard]] std::string output_problem(const std::string& output);

/// Why `dir` cannot hold output files, or empty: it is something other than a directory,
/// or it could not be made (the reason).
[[nodiscard]] std::string output_directory_problem(const std::string& dir);

}  // namespace scenekb::cli
