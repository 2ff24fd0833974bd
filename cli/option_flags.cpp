#include "option_flags.h"

#include <ostream>

#include "command.h"

namespace scenekb::cli {

void require_valid(const engine::OptionProblems& problems, const FlagsOfFields& flags,
                   std::ostream& err) {
  if (problems.empty()) return;
  for (const engine::OptionProblem& p : problems) {
    auto it = flags.find(p.field);
    err << "scenekb: error: " << (it != flags.end() ? it->second : p.field) << " " << p.message
        << "\n";
  }
  err << "Run 'scenekb --help' for the commands, 'scenekb COMMAND --help' for one.\n";
  throw UsageError{};
}

}  // namespace scenekb::cli
