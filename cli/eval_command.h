// `scenekb eval --rules FILE --facts FACTS [--query PATTERN] [--json] [--watch]`: the facts
// that hold; with --watch, the rules reloaded on every save and each change set printed.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> eval_command();

}  // namespace scenekb::cli
