// `scenekb builtins [NAME...] [--markdown]`: every function rule files can call, with its
// parameters (names, records, units) and what it returns, from the same table the rule
// compiler checks calls against. docs/builtins.md is its --markdown output.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> builtins_command();

}  // namespace scenekb::cli
