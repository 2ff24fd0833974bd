// The experiments' results as the paper shows them: tables (Markdown, and CSV with a row per
// trial and step, from which every table follows) and plots (PNG, Fig. 6 style), each
// beside the per-source evidence that tells perception losses from rule losses.
#pragma once

#include <string>
#include <vector>

#include "experiment_runner.h"

namespace scenekb::cli {

struct Report {
  std::string markdown;
  std::string csv;
  /// PNG files written, relative to the output directory.
  std::vector<std::string> plots;
};

/// The report of one experiment's trials (all of one `experiment`), its plots written
/// into `dir`. @throws PerceptionError for a plot that cannot be written.
Report report(const std::string& experiment, const std::vector<TrialResult>& results,
              const std::string& dir);

}  // namespace scenekb::cli
