// The `scenekb` command line, as a function so that tests run it in-process.
#pragma once

#include <chrono>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace scenekb::cli {

/// How `eval --watch` polls. The command line polls forever; tests stop it.
struct WatchControl {
  /// Called before each poll with its number (1, 2, ...); false stops watching.
  std::function<bool(int tick)> keep_watching;
  std::chrono::milliseconds interval{200};
};

/// Runs `scenekb <args...>` (args excludes the program name), writing results to `out` and
/// diagnostics to `err`; a command told to read `-` reads `in` (standard input when null).
/// Returns the exit status: 0 success, 1 errors in the input (or, for explain, an atom that
/// does not hold), 2 bad usage. `watch` (optional) controls `--watch`.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        const WatchControl* watch = nullptr, std::istream* in = nullptr);

}  // namespace scenekb::cli
