// `scenekb state --rules R STREAM [--at STEP] --format json|pddl|asp [--goal G]`: the KB after
// that step of an observation stream (the last without --at), as a task planner reads it:
// the versioned state JSON (docs/state.schema.json), a PDDL blocks-world problem
// (examples/planning/blocksworld.pddl) or ASP facts for clingo
// (examples/planning/blocksworld.lp).
//
// `scenekb whatif --rules R STREAM [--at STEP] [--retract FACT]... [--assert FACT]...
// [--pick ID] [--place-on ID ON] ...`: the change set those steps would make, committed
// nothing (WorldModel::preview).
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> state_command();
std::unique_ptr<Command> whatif_command();

}  // namespace scenekb::cli
