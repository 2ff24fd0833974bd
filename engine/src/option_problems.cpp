#include "scenekb/engine/option_problems.h"

namespace scenekb::engine {

namespace {
std::string describe(std::string_view options_name, const OptionProblems& problems) {
  std::string out(options_name);
  out += ": ";
  for (std::size_t i = 0; i < problems.size(); ++i)
    out += (i > 0 ? "; " : "") + problems[i].field + " " + problems[i].message;
  return out;
}
}  // namespace

void add_nested(OptionProblems& to, std::string_view prefix, const OptionProblems& nested) {
  for (const OptionProblem& p : nested)
    to.push_back({std::string(prefix) + "." + p.field, p.message});
}

InvalidOptions::InvalidOptions(std::string_view options_name, OptionProblems problems)
    : std::invalid_argument(describe(options_name, problems)), problems_(std::move(problems)) {}

void require_valid_options(std::string_view options_name, OptionProblems problems) {
  if (!problems.empty()) throw InvalidOptions(options_name, std::move(problems));
}

}  // namespace scenekb::engine
