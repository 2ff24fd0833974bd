// `scenekb check FILE...`: loads rule files and reports every problem, or a summary.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> check_command();

}  // namespace scenekb::cli
