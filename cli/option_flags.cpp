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

CLI::Option* add_rules_option(CLI::App& app, std::vector<std::string>& files,
                              const std::string& description) {
  return app.add_option("--rules", files, description)
      ->type_name("FILE")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace scenekb::cli
