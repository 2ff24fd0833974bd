#include "run_limits.h"

#include "option_flags.h"
#include "validators.h"

namespace scenekb::cli {

void Limits::declare_input(CLI::App& app, const std::string& what) {
  app.add_option("--max-input-bytes", max_input_bytes, "refuse " + what + " larger than this")
      ->capture_default_str()
      ->check(kCount);
}

void Limits::declare_engine(CLI::App& app) {
  app.add_option("--max-facts", max_facts, "stop with an error past this many facts")
      ->capture_default_str()
      ->check(kCount);
  app.add_option("--max-justifications", max_justifications,
                 "stop with an error past this many derivations")
      ->capture_default_str()
      ->check(kCount);
}

void Limits::declare_explain_depth(CLI::App& app, const std::string& flag) {
  explain_flag_ = flag;
  app.add_option(flag, explain_depth, "how many derivation steps deep an explanation goes")
      ->capture_default_str()
      ->check(kCount);
  explain_width_flag_ = flag == "--depth" ? "--width" : "--explain-width";
  app.add_option(explain_width_flag_, explain_width,
                 "how many reasons of one step an explanation shows")
      ->capture_default_str()
      ->check(kCount);
  explain_lines_flag_ = flag == "--depth" ? "--lines" : "--explain-lines";
  app.add_option(explain_lines_flag_, explain_lines,
                 "about how many lines an explanation takes (the deeper steps past them are "
                 "said to be left out)")
      ->capture_default_str()
      ->check(kCount);
}

engine::EngineOptions Limits::engine_options() const {
  engine::EngineOptions options;
  options.max_facts = max_facts;
  options.max_justifications = max_justifications;
  options.explain_depth = explain_depth;
  options.explain_width = explain_width;
  options.explain_lines = explain_lines;
  return options;
}

void Limits::require_valid(std::ostream& err) const {
  engine::OptionProblems problems = engine_options().validate();
  if (max_input_bytes < 1) problems.push_back({"max_input_bytes", "must be at least 1"});
  cli::require_valid(problems,
                     {{"max_facts", "--max-facts"},
                      {"max_justifications", "--max-justifications"},
                      {"explain_depth", explain_flag_},
                      {"explain_width", explain_width_flag_},
                      {"explain_lines", explain_lines_flag_},
                      {"max_input_bytes", "--max-input-bytes"}},
                     err);
}

}  // namespace scenekb::cli
