// Options structs check themselves (validate(), engine/option_problems.h); the command line
// reports what they find under the flag that set each field, as a wrong command line.
// CLI11's validators (validators.h) check only that a value is of its kind (a number, a
// count): its range is the options' own to say.
#pragma once

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "scenekb/engine/option_problems.h"

namespace scenekb::cli {

/// Which flag sets each field: {"threshold", "--threshold"}.
using FlagsOfFields = std::map<std::string, std::string>;

/// Writes each problem on `err` as "scenekb: error: --flag must ..." (a field no flag sets is
/// named as the options name it), and throws UsageError if there is any.
void require_valid(const engine::OptionProblems& problems, const FlagsOfFields& flags,
                   std::ostream& err);

/// Declares `--rules FILE` on `app`, given once per file (later files override parameters
/// of earlier ones), into `files`; what the command does without it is in `description`.
CLI::Option* add_rules_option(CLI::App& app, std::vector<std::string>& files,
                              const std::string& description);

}  // namespace scenekb::cli
