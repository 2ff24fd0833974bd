#include "rule_inputs.h"

#include <ostream>

#include "command.h"
#include "option_flags.h"

namespace scenekb::cli {

void RuleInputs::declare(CLI::App& app) {
  add_rules_option(app, rules, "a rule file (several: later ones override parameters)")->required();
  app.add_option("--facts", facts, "the facts file: YAML or JSON lines")
      ->required()
      ->type_name("FACTS")
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  limits.declare_input(app, "a rule or facts file");
  limits.declare_engine(app);
}

rules::Query parse_query(const std::string& text, LoadedRules& loaded, std::ostream& err) {
  try {
    return rules::Query::parse(text, loaded.engine(), loaded.rules(), "<query>");
  } catch (const rules::QueryError& e) {
    err << e.formatted();
    throw UsageError{};
  }
}

void check_atom(const std::string& text, LoadedRules& loaded, std::ostream& err) {
  try {
    rules::check_ground_atom(text, loaded.engine(), loaded.rules(), "<atom>");
  } catch (const rules::QueryError& e) {
    err << e.formatted();
    throw UsageError{};
  }
}

engine::Atom parse_atom(const std::string& text, LoadedRules& loaded, std::ostream& err) {
  try {
    return rules::parse_ground_atom(text, loaded.engine(), loaded.rules(), "<atom>");
  } catch (const rules::QueryError& e) {
    err << e.formatted();
    throw UsageError{};
  }
}

}  // namespace scenekb::cli
