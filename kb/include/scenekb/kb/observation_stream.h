// The observation stream: one JSON object per line, so that any detector can feed the world
// model (schema in docs/world-model.md):
//
//   {"t": 0.0, "camera": {"position": [0.0, -0.6, 0.5], "orientation": [w, x, y, z]}}
//   {"t": 0.1, "recognition": {"source": "linemod_hs", "type": "cube", "color": "red",
//               "size": "small", "position": [x, y, z], "orientation": [w, x, y, z],
//               "extents": [0.05, 0.05, 0.05], "similarity": 0.97}}
//   {"t": 0.1, "segment": {"centroid": [x, y, z], "orientation": [w, x, y, z],
//               "extents": [ex, ey, ez], "points": 812, "hsv": [h, s, v]}}
//   {"t": 0.2, "tick": {}}
//
// Unknown fields are ignored. A malformed line (not JSON, a missing or mistyped field, a
// number that is not finite, a negative extent, a zero quaternion, an unknown source, a time
// earlier than the line before) is reported with its line and column and skipped; the lines
// after it are read as usual. Blank lines are skipped.
#pragma once

#include <iosfwd>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "scenekb/kb/observations.h"

namespace scenekb::kb {

struct StreamProblem {
  int line = 0;
  int column = 0;  // 1-based; 0 when the whole line is at fault
  std::string message;
};

struct StreamOptions {
  /// The recognition sources accepted; another is a malformed line.
  std::set<std::string> sources = {"linemod", "linemod_hs"};
};

/// Reads a stream line by line, remembering the last time so that one going backwards is
/// refused.
class ObservationReader {
 public:
  explicit ObservationReader(StreamOptions options = {});

  /// The observation on line `line`, or nothing (with a problem added, unless the line is
  /// blank).
  std::optional<Observation> read_line(std::string_view text, int line,
                                       std::vector<StreamProblem>& problems);

 private:
  StreamOptions options_;
  std::optional<double> last_t_;
};

struct StreamEntry {
  int line = 0;
  Observation observation;
};

/// Every observation of `in`, in order, with its line; the malformed lines' problems in
/// `problems`.
std::vector<StreamEntry> read_observations(std::istream& in, std::vector<StreamProblem>& problems,
                                           StreamOptions options = {});

}  // namespace scenekb::kb
