// An observation stream named on the command line (a file, or - for standard input), opened
// as replay, state and whatif read it: a regular file of bounded size, so that a directory,
// /dev/zero or a FIFO that never ends does not hang the command.
#pragma once

#include <fstream>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include "command.h"
#include "run_limits.h"
#include "scenekb/kb/observation_stream.h"
#include "scenekb/kb/world_model.h"

namespace scenekb::cli {

/// The stream `path` names: standard input for "-", else `file` opened. Null (reported on
/// `err`) for a missing, irregular, unreadable or too large file.
std::istream* open_stream(const std::string& path, std::size_t max_bytes, std::ifstream& file,
                          std::istream& stdin_stream, std::ostream& err);

/// How feeding a stream ended.
struct StreamRun {
  bool cut_short = false;  // a line too long to skip, or the input limit: reported
  bool stopped = false;    // `after` said stop
  bool skipped = false;    // a malformed line or a refused observation: reported, skipped
};

/// Feeds `model` the observations of `in` in order, up to line `last_line` (a later one is
/// read, not taken); after each one it takes, calls `after(line, observation, changes)`,
/// which returns false to stop. A malformed line or an observation the model refuses is
/// reported on `err` (at its line) and skipped.
StreamRun feed_stream(
    kb::WorldModel& model, std::istream& in, const kb::StreamOptions& options,
    std::uint64_t max_bytes, std::ostream& err,
    const std::function<bool(int, const kb::Observation&, const engine::ChangeSet&)>& after,
    std::optional<std::size_t> last_line = std::nullopt);

/// How observe_stream ended: the exit status (1 after a problem, reported), and whether
/// the model is the one asked for (every line through `at` read; some may have been
/// malformed and skipped) or not (the stream could not be read, or was cut short, or `at`
/// names no observation): then nothing should be printed from it.
struct StreamOutcome {
  int status = 0;
  bool usable = true;
};

/// Feeds the stream's observations to `model` in order, through the one at line `at` (all of
/// them without it). A malformed line or an observation the model refuses is reported and
/// skipped (the status is then 1).
StreamOutcome observe_stream(kb::WorldModel& model, const std::string& path,
                             std::optional<std::size_t> at, const Limits& limits, Io& io);

}  // namespace scenekb::cli
