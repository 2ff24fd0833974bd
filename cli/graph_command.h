// `scenekb graph --dot`: the dependency graph of facts and justifications, as Graphviz DOT.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> graph_command();

}  // namespace scenekb::cli
