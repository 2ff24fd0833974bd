// The paper's experiments (Section IV) as scenarios `scenekb experiment` runs: each trial is
// a scenario written out as YAML (so that `scenekb run` repeats it), the rule files it runs
// with, and the LINE-MOD threshold. A trial's seed draws its colours, the small gaps,
// offsets and turns of hand-placed blocks, and the camera's noise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace scenekb::cli {

struct Trial {
  std::string experiment;  // registration, stacks, identity, threshold
  std::string variant;     // horizontal, away, ...; "no exemption" ...
  std::uint64_t seed = 0;
  std::string scenario;  // the scenario's YAML text
  bool segmentation_exemption = true;
  /// Whether the segment classifier names segments after LINE-MOD&HS (off: the paper's
  /// perception, LINE-MOD&HS alone).
  bool segment_classifier = true;
  double threshold = 0.95;  // LINE-MOD's, and the rule file's min_similarity with it
  /// For file names: "registration-horizontal_no_exemption-seed100".
  [[nodiscard]] std::string name() const;
};

/// What the trials of an experiment are built from.
struct TrialInputs {
  std::string models_path;  // the block set (examples/scenarios/blocks.yaml)
  std::vector<std::uint64_t> seeds;
  double rate_hz = 30;  // the camera's frames per second of scenario time
};

/// Rows of six touching cubes, placed one by one: across the camera's view (horizontal),
/// going away from it, coming towards it, and a diagonal touching at the corners; each with
/// and without the segmentation exemption, and each of those with the segment classifier and
/// with LINE-MOD&HS alone (variants "... linemod_hs alone"), the paper's perception.
std::vector<Trial> registration_trials(const TrialInputs& in);
/// A stack of six cubes, placed one on the other.
std::vector<Trial> stack_trials(const TrialInputs& in);
/// Fig. 7 / 8: four cubes (small and large, blue and green) and three cylinders registered,
/// all removed, and put back one by one in a shuffled order 2 cm off; in the light they
/// were registered in, and dimmed to 0.6 for the returns.
std::vector<Trial> identity_trials(const TrialInputs& in);
/// The horizontal row with clutter behind it (shapes no model knows, one of a block's
/// colour), at LINE-MOD thresholds 0.95, 0.90, 0.85 and 0.80.
std::vector<Trial> threshold_trials(const TrialInputs& in);

}  // namespace scenekb::cli
