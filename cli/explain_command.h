// `scenekb explain ATOM` (why a fact holds: its justification tree) and `scenekb why-not
// ATOM` (for each rule that could derive it, what fails), over rule and facts files.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> explain_command();
std::unique_ptr<Command> why_not_command();

}  // namespace scenekb::cli
