// The `scenekb` command line, as a function so that tests run it in-process.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace scenekb::cli {

/// Runs `scenekb <args...>` (args excludes the program name), writing results to `out` and
/// diagnostics to `err`. Returns the exit status: 0 success, 1 errors in the input (or, for
/// explain, an atom that does not hold), 2 bad usage.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace scenekb::cli
