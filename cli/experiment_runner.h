// One trial of an experiment run as `scenekb run` runs a scenario, measured against the
// truth of the table: after each step (at its last frame) the KB scored (episode_score.h);
// on every frame what each source said of each block, so that a reader can tell a loss of
// perception from a loss of the rules.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "experiment_trials.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/episode_score.h"
#include "scenekb/perception/linemod.h"

namespace scenekb::cli {

/// The KB at the end of a step (the last frame before the next one).
struct StepMeasure {
  std::vector<std::string> placed;  // the names the step placed (several steps at one time)
  std::vector<std::string> removed;
  std::vector<std::string> on_table;  // every object on the table then, by name
  perception::KbScore score;
  std::vector<kb::Relation> relations;
  /// Objects of no model (clutter) whose KB object has a type: taken for a block.
  std::size_t clutter_named = 0;
};

/// Over the frames a block was on the table: how many, and on how many each source saw it.
struct BlockEvidence {
  std::size_t frames = 0, in_segment = 0, recognised = 0, recognised_right = 0;
  std::map<std::string, std::size_t> right_by;  // frames recognised right, by source
};

struct TrialResult {
  Trial trial;
  std::vector<StepMeasure> steps;
  std::map<std::string, BlockEvidence> evidence;  // by block name
  std::size_t frames = 0;
  /// Recognitions within the match distance of no block of their type, colour and size.
  std::size_t false_recognitions = 0;
  std::string error;  // the trial could not run: why
};

/// Where a trial's files go and what it runs with.
struct TrialSetup {
  std::string rules_path;  // the tabletop rule file the variants include
  std::string work_dir;    // scenarios/ and rules/ are written here
  std::shared_ptr<const perception::LinemodRecognizer> recognizer;
};

/// The rule file a trial runs: the tabletop file itself, or, for a variant, one in
/// `work_dir/rules/` that includes it and changes what the variant changes.
std::string rule_variant_path(const Trial& trial, const TrialSetup& setup);
/// Writes the variant's rule file (nothing for the tabletop file itself). Before trials run
/// on several threads: they all read it. @throws std::runtime_error if it cannot be written.
void write_rule_variant(const Trial& trial, const TrialSetup& setup);

/// Writes the trial's scenario, runs and measures it (its rule variant written before).
/// A trial that cannot run says why in `error` (the others go on).
TrialResult run_trial(const Trial& trial, const TrialSetup& setup);

}  // namespace scenekb::cli
