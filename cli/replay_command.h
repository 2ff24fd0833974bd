// `scenekb replay --rules FILE STREAM`: an observation stream (JSON lines, a file or `-`) run
// through a world model, step by step: each step's change set and the KB after it (text, or
// a JSON object a line; with --changes, only what changed). Malformed lines are reported
// with their line and skipped (exit status 1). --explain FACT --at STEP and --history ID ask
// why.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> replay_command();

}  // namespace scenekb::cli
