// `scenekb replay`: an observation stream run through a world model, step by step.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>

namespace scenekb::cli {

struct ReplayOptions {
  std::string rules;                   // the rule file
  std::string stream;                  // JSON lines of observations
  bool json = false;                   // one JSON object per step instead of text
  std::optional<std::string> explain;  // an atom to explain ...
  std::optional<int> at;               // ... after this step (a line of the stream)
  std::optional<std::string> history;  // an object whose history to show (at `at` or the end)
  std::size_t max_facts = 0;           // 0: the engine's default
  std::size_t max_justifications = 0;
  std::size_t explain_depth = 0;
  std::size_t max_input_bytes = std::size_t{1} << 30;  // a larger stream is refused
};

/// Replays the stream: for each observation line (a step, numbered by its line), the change
/// set and the KB. Malformed lines are reported on `err` with their line and skipped. Exit
/// status: 0, or 1 if the rules did not load, the stream could not be read, or a line was
/// skipped; 2 for a wrong --explain, or --at with nothing to show there.
int replay(const ReplayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace scenekb::cli
