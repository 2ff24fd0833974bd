#include "check_command.h"

#include <ostream>

#include "loaded_rules.h"
#include "run_limits.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::cli {

namespace {

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string summary_of(const rules::RuleSet& set) {
  std::string files;
  for (const std::string& f : set.files()) files += (files.empty() ? "" : ", ") + f;
  return files + ": ok, " + plural(set.rules().size(), "rule") + ", " +
         plural(set.updates().size(), "update") + ", " + plural(set.params().size(), "param") +
         ", " + std::to_string(set.strata()) + (set.strata() == 1 ? " stratum" : " strata") + "\n";
}

class CheckCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "check"; }
  [[nodiscard]] std::string summary() const override {
    return "check rule files and report every problem";
  }
  void declare(CLI::App& app) override {
    app.add_option("files", files_, "rule files")->required()->type_name("FILE");
    limits_.declare_input(app, "a rule file");
  }
  int run(Io& io) override {
    limits_.require_valid(io.err);
    rules::LoadResult r = rules::load_rule_files(files_, load_options(limits_));
    io.err << rules::format(r.diagnostics, r.sources);
    if (!r.rules) return 1;
    io.out << summary_of(*r.rules);
    return 0;
  }

 private:
  std::vector<std::string> files_;
  Limits limits_;
};

}  // namespace

std::unique_ptr<Command> check_command() { return std::make_unique<CheckCommand>(); }

}  // namespace scenekb::cli
