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
    auto* plan = app.add_flag("--plan", plan_,
                              "print how each rule and update is evaluated: the join order, the "
                              "index each scan uses, and why a scan of every fact has no band");
    app.add_option("--facts", facts_,
                   "with --plan: load these facts first, since join order follows the KB's sizes")
        ->type_name("FILE")
        ->needs(plan);
    app.add_option("--rule", only_, "with --plan: only the plans of this rule or update")
        ->type_name("NAME")
        ->needs(plan);
    limits_.declare_input(app, "a rule file");
  }
  int run(Io& io) override {
    limits_.require_valid(io.err);
    if (plan_) return print_plans(io);
    rules::LoadResult r = rules::load_rule_files(files_, load_options(limits_));
    io.err << rules::format(r.diagnostics, r.sources);
    if (!r.rules) return 1;
    io.out << summary_of(*r.rules);
    return 0;
  }

 private:
  int print_plans(Io& io) {
    LoadedRules loaded(limits_);
    if (!loaded.read(files_, facts_, io.err)) return 1;
    if (!facts_.empty() && !loaded.apply_facts(io.err)) return 1;
    bool found = false;
    for (const engine::PlanDescription& d : loaded.engine().describe_plans()) {
      if (!only_.empty() && d.owner != "rule " + only_ && d.owner != "update " + only_ &&
          !d.owner.starts_with("rule " + only_ + " (")) {
        continue;
      }
      io.out << (found ? "\n" : "") << d.to_string();
      found = true;
    }
    if (!only_.empty() && !found) {
      io.err << "error: no rule or update named '" << only_ << "'\n";
      return 2;
    }
    return 0;
  }

  std::vector<std::string> files_;
  bool plan_ = false;
  std::string facts_;
  std::string only_;
  Limits limits_;
};

}  // namespace

std::unique_ptr<Command> check_command() { return std::make_unique<CheckCommand>(); }

}  // namespace scenekb::cli
