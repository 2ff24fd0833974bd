// The observation stream: one JSON object per line, so that any detector can feed the world
// model, and perception's output can be recorded once and replayed through the rules many
// times (schema in docs/world-model.md):
//
//   {"t": 0.0, "camera": {"position": [0.0, -0.6, 0.5], "orientation": [w, x, y, z]}}
//   {"t": 0.1, "recognition": {"source": "linemod_hs", "type": "cube", "color": "red",
//               "size": "small", "position": [x, y, z], "orientation": [w, x, y, z],
//               "extents": [0.05, 0.05, 0.05], "similarity": 0.97}}
//   {"t": 0.1, "segment": {"centroid": [x, y, z], "orientation": [w, x, y, z],
//               "extents": [ex, ey, ez], "points": 812, "hsv": [h, s, v]}}
//   {"t": 0.2, "tick": {}}
//
// write_observation() writes a line that the reader reads back as the same observation.
// Unknown fields are ignored. A malformed line (not JSON, a key given twice, a missing or
// mistyped field, what observation_problem() refuses, a source not among those accepted, a
// time earlier than the line before, a line longer than the limit) is reported with its line
// (and column, where the JSON syntax is at fault) and skipped; the lines after it are read as
// usual. Blank lines are skipped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "scenekb/engine/option_problems.h"
#include "scenekb/kb/observations.h"
#include "scenekb/rules/diagnostics.h"

namespace scenekb::kb {

struct StreamOptions {
  /// The recognition sources accepted; empty (the default): any. A recognition of another
  /// source is a malformed line.
  std::set<std::string> sources;
  /// The name diagnostics give the stream ("stream.jsonl:3:1: error: ...").
  std::string file = "<stream>";
  /// A longer line is reported and skipped, unread: parsing JSON takes about 17 bytes of
  /// memory per byte of line, and no observation needs more than a few hundred.
  std::size_t max_line_bytes = std::size_t{1} << 20;

  /// A line limit of 0, an empty file name, by name (engine/option_problems.h).
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// Reads a stream line by line, remembering the last time so that one going backwards is
/// refused.
class ObservationReader {
 public:
  /// @throws engine::InvalidOptions for options with a problem (validate()).
  explicit ObservationReader(StreamOptions options = {});

  /// The observation on line `line`, or nothing (with an error added, unless the line is
  /// blank).
  std::optional<Observation> read_line(std::string_view text, int line,
                                       rules::Diagnostics& diagnostics);

  [[nodiscard]] const StreamOptions& options() const { return options_; }

 private:
  StreamOptions options_;
  std::optional<double> last_t_;
};

struct StreamEntry {
  int line = 0;
  Observation observation;
};

/// Reads the next line of `in` into `text` (without its newline), holding at most
/// `max_bytes` of it: a longer line is read to its end and dropped (`text` empty). Each byte
/// read, the newline and a dropped line's included, is taken from `budget`: when it runs out
/// the reading stops there (kBudgetSpent), so that an endless input (a pipe from /dev/zero)
/// ends.
enum class LineRead { kLine, kTooLong, kEnd, kBudgetSpent };
LineRead read_bounded_line(std::istream& in, std::string& text, std::size_t max_bytes,
                           std::uint64_t& budget);

/// A stream's observations one at a time: each line bounded (StreamOptions::max_line_bytes),
/// the bytes read bounded too (`max_bytes`: an endless pipe ends), malformed lines reported
/// and skipped. What read_observations() and `scenekb replay` read with.
class StreamReader {
 public:
  /// @throws engine::InvalidOptions for options with a problem.
  StreamReader(std::istream& in, StreamOptions options, std::uint64_t max_bytes = UINT64_MAX);
  /// The next observation, or none at the end of the stream. The lines skipped on the way
  /// (malformed, too long) are errors in `diagnostics`.
  std::optional<StreamEntry> next(rules::Diagnostics& diagnostics);
  /// Why the reading ended before the stream did (`max_bytes` read, or more lines than a line
  /// number holds), once next() has returned none.
  [[nodiscard]] const std::optional<rules::Diagnostic>& cut_short() const { return cut_short_; }

 private:
  std::istream& in_;
  ObservationReader reader_;
  std::uint64_t max_bytes_, budget_;
  int line_ = 0;
  bool done_ = false;
  std::optional<rules::Diagnostic> cut_short_;
};

/// Every observation of `in`, in order, with its line; the malformed lines' errors in
/// `diagnostics`.
std::vector<StreamEntry> read_observations(std::istream& in, rules::Diagnostics& diagnostics,
                                           const StreamOptions& options = {});

/// The line (without a newline) that the reader reads back as `observation`, every number
/// written so that it reads back as the same double. Quaternions are written as they are;
/// the reader normalises one that is off unit length by more than rounding, so an
/// observation with unit quaternions (as every one read is) reads back exactly.
/// @throws std::invalid_argument for what a stream cannot carry: what
/// observation_problem() names, a camera with one field of view but not the other, text
/// that is not UTF-8.
std::string write_observation(const Observation& observation);

}  // namespace scenekb::kb
