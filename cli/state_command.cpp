#include "state_command.h"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>

#include "kb_text.h"
#include "option_flags.h"
#include "run_limits.h"
#include "scenekb/kb/state.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/rules/query.h"
#include "stream_input.h"
#include "validators.h"

namespace scenekb::cli {

namespace {

// A finite number in the rule language's decimal notation (not hex, not inf or nan).
std::optional<double> number(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789+-.eE") != std::string::npos) return {};
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return {};
  return v;
}

// What both commands share: the rule files, the stream, the step, the limits.
struct StreamAt {
  std::vector<std::string> rules;
  std::string stream;
  std::optional<std::size_t> at;
  Limits limits;

  void declare(CLI::App& app) {
    add_rules_option(app, rules, "the world model's rule files")->required();
    app.add_option("stream", stream, "the observations, one JSON object a line; - for stdin")
        ->required()
        ->type_name("STREAM");
    app.add_option("--at", at, "after this step (a line of the stream); default: the last")
        ->type_name("STEP")
        ->check(kPositiveCount);
    limits.declare_input(app, "a stream");
    limits.declare_engine(app);
  }
  // The model after the stream (to --at): null, with the status in `status`, if there is
  // none to show (the rules do not load, the stream cannot be read, --at names no line).
  std::unique_ptr<kb::WorldModel> model(Io& io, int& status) {
    limits.require_valid(io.err);
    std::unique_ptr<kb::WorldModel> m;
    try {
      m = std::make_unique<kb::WorldModel>(rules, limits.engine_options());
    } catch (const kb::RuleFileError& e) {
      io.err << e.what();
      status = 1;
      return nullptr;
    }
    const StreamOutcome outcome = observe_stream(*m, stream, at, limits, io);
    status = outcome.status;
    if (!outcome.usable) return nullptr;
    return m;
  }
};

class StateCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "state"; }
  [[nodiscard]] std::string summary() const override {
    return "the KB after a step of an observation stream, for a planner: state JSON, a PDDL "
           "problem or ASP facts";
  }
  void declare(CLI::App& app) override {
    input_.declare(app);
    app.add_option("--format", format_, "json (scenekb.state v1), pddl or asp")
        ->capture_default_str()
        ->check(CLI::IsMember({"json", "pddl", "asp"}));
    app.add_option("--goal", goal_,
                   "with --format pddl: the problem's goal, e.g. '(and (on obj1 obj2))'")
        ->type_name("FORMULA");
    app.add_option("--problem", problem_, "with --format pddl: the problem's name")
        ->capture_default_str()
        ->each([this](const std::string&) { problem_given_ = true; });
  }
  int run(Io& io) override {
    if ((goal_ || problem_given_) && format_ != "pddl") {
      io.err << "scenekb: error: --goal and --problem are for --format pddl (an ASP goal is "
                "facts of its own: examples/planning/blocksworld.lp)\n";
      return 2;
    }
    const kb::PddlProblem problem{problem_, "blocksworld", goal_.value_or("")};
    if (format_ == "pddl") {
      if (const std::string p = kb::pddl_problem_problem(problem); !p.empty()) {
        io.err << "scenekb: error: "
               << (goal_ && p.find("goal") != std::string::npos ? "--goal" : "--problem") << ": "
               << p << "\n";
        return 2;
      }
    }
    int status = 0;
    std::unique_ptr<kb::WorldModel> model = input_.model(io, status);
    if (!model) return status;
    const kb::SceneState s = model->state();
    try {
      if (format_ == "json") {
        io.out << kb::to_json_text(s) << "\n";
      } else if (format_ == "pddl") {
        io.out << kb::to_pddl(s, problem);
      } else {
        io.out << kb::to_asp(s);
      }
    } catch (const std::invalid_argument& e) {
      io.err << "scenekb: error: " << e.what() << "\n";
      return 1;
    }
    if (!written(io.out, io.err)) return 1;
    return status;
  }

 private:
  StreamAt input_;
  std::string format_ = "json";
  std::optional<std::string> goal_;
  std::string problem_ = "scene";
  bool problem_given_ = false;
};

class WhatIfCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "whatif"; }
  [[nodiscard]] std::string summary() const override {
    return "what facts in or out and actions would change after a step of a stream, "
           "committed nothing";
  }
  void declare(CLI::App& app) override {
    input_.declare(app);
    app.add_option("--retract", retract_, "a premise out, e.g. 'in_scene(obj1)'")
        ->type_name("FACT");
    app.add_option("--assert", assert_, "a premise in")->type_name("FACT");
    app.add_option("--pick", pick_, "the robot picks this object")->type_name("ID");
    CLI::Option* on =
        app.add_option("--place-on", place_on_, "... and puts it on another: OBJECT BASE")
            ->type_name("ID ID")
            ->expected(2);
    app.add_option("--place-on-table", place_on_table_, "... or on the table: OBJECT X Y")
        ->type_name("ID X Y")
        ->expected(3)
        ->excludes(on);
  }
  int run(Io& io) override {
    int status = 0;
    std::unique_ptr<kb::WorldModel> model = input_.model(io, status);
    if (!model) return status;
    // Facts first (in the order given, retractions then assertions), then the actions, each
    // a tenth of a second after the last observation.
    kb::Hypothesis h;
    for (const std::string& f : retract_) h.retract(f);
    for (const std::string& f : assert_) h.assert_fact(f);
    double t = model->engine().now().value_or(0);
    if (pick_) h.act({t += 0.1, kb::Pick{*pick_}});
    if (place_on_.size() == 2) h.act({t += 0.1, kb::PlaceOn{place_on_[0], place_on_[1]}});
    if (place_on_table_.size() == 3) {
      const std::optional<double> x = number(place_on_table_[1]);
      const std::optional<double> y = number(place_on_table_[2]);
      if (!x || !y) {
        io.err << "scenekb: error: --place-on-table: X and Y must be finite decimal numbers\n";
        return 2;
      }
      h.act({t += 0.1, kb::PlaceOnTable{place_on_table_[0], *x, *y}});
    }
    engine::ChangeSet changes;
    try {
      changes = model->preview(h);
    } catch (const rules::QueryError& e) {
      io.err << e.formatted();
      return 2;
    } catch (const kb::ActionRefused& e) {
      io.err << "scenekb: error: " << e.what() << "\n";
      return 1;
    } catch (const engine::EngineError& e) {
      // A fact the engine refuses (a derived predicate asserted): the command line's.
      io.err << "scenekb: error: " << e.what() << "\n";
      return 2;
    } catch (const std::invalid_argument& e) {
      io.err << "scenekb: error: " << e.what() << "\n";
      return 2;
    }
    const ChangeText text = change_text(*model, changes);
    io.out << "would change: " << text.in.size() << " in, " << text.out.size() << " out\n";
    for (const std::string& a : text.in) io.out << "  +" << a << "\n";
    for (const std::string& a : text.out) io.out << "  -" << a << "\n";
    if (!written(io.out, io.err)) return 1;
    return status;
  }

 private:
  StreamAt input_;
  std::vector<std::string> retract_, assert_;
  std::optional<std::string> pick_;
  std::vector<std::string> place_on_, place_on_table_;
};

}  // namespace

std::unique_ptr<Command> state_command() { return std::make_unique<StateCommand>(); }
std::unique_ptr<Command> whatif_command() { return std::make_unique<WhatIfCommand>(); }

}  // namespace scenekb::cli
