#include "experiment_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "experiment_report.h"
#include "experiment_runner.h"
#include "experiment_trials.h"
#include "option_flags.h"
#include "output_paths.h"
#include "perceive_command.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/model_file.h"
#include "validators.h"

namespace scenekb::cli {

namespace {

namespace sp = scenekb::perception;
namespace fs = std::filesystem;

// "100-109", "3", "1,4,9" (and ranges in a list): the seeds, in order given; empty with
// `problem` set for anything else.
std::vector<std::uint64_t> parse_seeds(const std::string& text, std::string& problem) {
  std::vector<std::uint64_t> seeds;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    const auto count = [&](const std::string& s, std::uint64_t& v) {
      const auto digit = [](char c) { return c >= '0' && c <= '9'; };
      if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), digit)) return false;
      v = std::stoull(s);
      return true;
    };
    std::uint64_t lo = 0, hi = 0;
    const bool ok = dash == std::string::npos
                        ? count(item, lo) && count(item, hi)
                        : count(item.substr(0, dash), lo) && count(item.substr(dash + 1), hi);
    if (!ok || hi < lo || hi - lo >= 10000 || seeds.size() + (hi - lo) >= 10000) {
      problem =
          "--seeds takes seeds or ranges of at most 10000 in all, such as 100-109 or "
          "1,5,7, not '" +
          text + "'";
      return {};
    }
    for (std::uint64_t s = lo; s <= hi; ++s) seeds.push_back(s);
    start = comma + 1;
  }
  return seeds;
}

class ExperimentCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "experiment"; }
  [[nodiscard]] std::string summary() const override {
    return "the paper's experiments (registration, stacks, identity, threshold) run on "
           "generated scenarios: tables (Markdown, CSV) and plots (PNG)";
  }

  void declare(CLI::App& app) override {
    app.add_option("experiment", experiment_, "which experiment, or all")
        ->required()
        ->check(CLI::IsMember({"registration", "stacks", "identity", "threshold", "all"}));
    app.add_option("--seeds", seeds_, "seeds, such as 100-109 or 1,4,9")->capture_default_str();
    app.add_option("--out", out_dir_, "where the tables, plots and scenarios go")
        ->capture_default_str()
        ->check(kNotEmpty);
    app.add_option("--models", models_, "the block set (a model file)")
        ->capture_default_str()
        ->check(kNotEmpty);
    add_rules_option(app, rules_,
                     "the rule file the trials run (default: rules/tabletop.yaml, else the "
                     "installed copy); its variants include it");
    app.add_option("--rate", rate_hz_, "frames per second of scenario time")
        ->capture_default_str()
        ->check(kFiniteNumber);
    app.add_option("--jobs", jobs_, "trials run at once, each on its own thread")
        ->capture_default_str()
        ->check(kPositiveCount);
  }

  int run(Io& io) override {
    std::string problem;
    TrialInputs inputs;
    inputs.seeds = parse_seeds(seeds_, problem);
    if (!problem.empty()) {
      io.err << "scenekb: error: " << problem << "\n";
      return 2;
    }
    if (!(rate_hz_ > 0 && rate_hz_ <= 1000)) {
      io.err << "scenekb: error: --rate must be within 0 < HZ <= 1000, not " << rate_hz_ << "\n";
      return 2;
    }
    if (jobs_ > 64) {
      io.err << "scenekb: error: --jobs must be at most 64\n";
      return 2;
    }
    inputs.rate_hz = rate_hz_;
    if (rules_.size() > 1) {
      io.err << "scenekb: error: experiment takes one --rules file (its variants include it)\n";
      return 2;
    }
    std::string rules = rules_.empty() ? default_rules_path() : rules_[0];
    if (rules.empty()) {
      io.err << "scenekb: error: no rule file: give --rules (rules/tabletop.yaml is not in the "
                "working directory, nor installed beside this program)\n";
      return 1;
    }
    if (std::string problem_dir = output_directory_problem(out_dir_); !problem_dir.empty()) {
      io.err << "scenekb: error: " << out_dir_ << ": --out " << problem_dir << "\n";
      return 1;
    }
    sp::ModelFile models;
    try {
      models = sp::read_model_file(models_);
      // The rule file must load before minutes of trials, not fail in each.
      kb::WorldModel check(rules);
    } catch (const rules::InputError& e) {
      io.err << e.what();
      return 1;
    }
    inputs.models_path = fs::absolute(models_).string();
    std::vector<std::string> experiments = {experiment_};
    if (experiment_ == "all") experiments = {"registration", "stacks", "identity", "threshold"};
    std::vector<Trial> trials;
    for (const std::string& e : experiments) {
      std::vector<Trial> more = e == "registration" ? registration_trials(inputs)
                                : e == "stacks"     ? stack_trials(inputs)
                                : e == "identity"   ? identity_trials(inputs)
                                                    : threshold_trials(inputs);
      trials.insert(trials.end(), more.begin(), more.end());
    }
    // Trained here first, so that models that give no templates are an error, not a
    // thread's exception; each other thread trains its own copy.
    std::shared_ptr<const sp::LinemodRecognizer> first;
    try {
      first = std::make_shared<const sp::LinemodRecognizer>(models.models, models.views);
    } catch (const std::invalid_argument& e) {
      io.err << "scenekb: error: " << models_ << ": " << e.what() << "\n";
      return 1;
    }
    try {
      TrialSetup setup;
      setup.rules_path = rules;
      setup.work_dir = out_dir_;
      for (const Trial& t : trials) write_rule_variant(t, setup);
    } catch (const std::runtime_error& e) {
      io.err << "scenekb: error: " << e.what() << "\n";
      return 1;
    }
    const std::vector<TrialResult> results = run_all(trials, models, first, rules, io.err);
    std::string all;
    for (const std::string& e : experiments) {
      std::vector<TrialResult> mine;
      std::copy_if(results.begin(), results.end(), std::back_inserter(mine),
                   [&](const TrialResult& r) { return r.trial.experiment == e; });
      const Report rep = report(e, mine, out_dir_);
      if (!write(fs::path(out_dir_) / (e + ".md"), rep.markdown, io.err) ||
          !write(fs::path(out_dir_) / (e + ".csv"), rep.csv, io.err))
        return 1;
      all += rep.markdown;
      for (const std::string& p : rep.plots)
        all.append("\n![").append(p).append("](").append(p).append(")\n");
      all += "\n";
    }
    io.out << all;
    const bool failed = std::any_of(results.begin(), results.end(),
                                    [](const TrialResult& r) { return !r.error.empty(); });
    return failed ? 1 : 0;
  }

 private:
  // Every trial, `jobs_` at once; each thread with its own recognizer, trained once.
  std::vector<TrialResult> run_all(const std::vector<Trial>& trials, const sp::ModelFile& models,
                                   const std::shared_ptr<const sp::LinemodRecognizer>& first,
                                   const std::string& rules, std::ostream& err) const {
    std::vector<TrialResult> results(trials.size());
    std::atomic<std::size_t> next{0};
    std::mutex report;
    std::size_t done = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto worker = [&](bool main_thread) {
      TrialSetup setup;
      setup.rules_path = rules;
      setup.work_dir = out_dir_;
      setup.recognizer =
          main_thread ? first
                      : std::make_shared<const sp::LinemodRecognizer>(models.models, models.views);
      for (std::size_t k = next++; k < trials.size(); k = next++) {
        results[k] = run_trial(trials[k], setup);
        const std::lock_guard<std::mutex> lock(report);
        ++done;
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        err << "scenekb experiment: " << done << " of " << trials.size() << " trials ("
            << trials[k].name() << ", " << results[k].frames << " frames), " << static_cast<int>(s)
            << " s" << (results[k].error.empty() ? "" : ": failed: " + results[k].error) << "\n";
      }
    };
    std::vector<std::thread> threads;
    const std::size_t n = std::min<std::size_t>(jobs_, std::max<std::size_t>(trials.size(), 1));
    for (std::size_t k = 1; k < n; ++k) threads.emplace_back(worker, false);
    worker(true);
    for (std::thread& t : threads) t.join();
    return results;
  }

  static bool write(const fs::path& path, const std::string& text, std::ostream& err) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    if (f) return true;
    err << "scenekb: error: " << path.string() << ": cannot be written\n";
    return false;
  }

  std::string experiment_;
  std::string seeds_ = "100-109";
  std::string out_dir_ = "results";
  std::string models_ = "examples/scenarios/blocks.yaml";
  std::vector<std::string> rules_;
  double rate_hz_ = 30;
  std::size_t jobs_ = 2;
};

}  // namespace

std::unique_ptr<Command> experiment_command() { return std::make_unique<ExperimentCommand>(); }

}  // namespace scenekb::cli
