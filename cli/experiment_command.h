// `scenekb experiment registration|stacks|identity|threshold|all`: the paper's experiments
// (Section IV) on scenarios generated per seed (tune on one set of seeds, report on
// another), each run as `scenekb run` runs one and measured against the truth of the table
// (experiment_runner.h); tables and plots written to --out (experiment_report.h), and the
// scenarios and rule-file variants beside them, so that any trial can be run again alone.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> experiment_command();

}  // namespace scenekb::cli
