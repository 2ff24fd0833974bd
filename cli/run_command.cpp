#include "run_command.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "kb_picture.h"
#include "kb_text.h"
#include "option_flags.h"
#include "output_paths.h"
#include "perceive_command.h"
#include "scenekb/engine/errors.h"
#include "scenekb/kb/json_export.h"
#include "scenekb/kb/observation_stream.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/episode.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/scenario.h"
#include "scenekb/rules/query.h"
#include "validators.h"

namespace scenekb::cli {

namespace {

namespace sp = scenekb::perception;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

std::string number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", x);
  return s;
}

std::string point(const Eigen::Vector3d& p) {
  char s[96];
  std::snprintf(s, sizeof s, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return s;
}

// A step as a person would say it, with where the file says it.
std::string describe(const sp::ScenarioStep& step) {
  std::string what;
  if (const auto* p = std::get_if<sp::Place>(&step.what)) {
    what = "place " + p->object.name +
           (p->object.model.empty() ? "" : " (" + p->object.model + ")") + " at " +
           point(p->position);
  } else if (const auto* r = std::get_if<sp::Remove>(&step.what)) {
    what = "remove " + r->name;
  } else if (const auto* m = std::get_if<sp::Move>(&step.what)) {
    what = "move " + m->name + " to " + point(m->position);
  } else if (const auto* h = std::get_if<sp::TurnHead>(&step.what)) {
    what = "turn the head to pan " + number(h->head.pan_deg) + ", tilt " +
           number(h->head.tilt_deg) + " degrees";
  } else {
    what = "light " + number(std::get<sp::Light>(step.what).illumination);
  }
  return step.at.to_string() + ": " + what;
}

Json truth_json(const sp::ScenarioState& state) {
  Json truth = Json::array();
  for (const sp::PlacedObject& o : state.truth)
    truth.push_back({{"name", o.name},
                     {"model", o.model},
                     {"position", {o.position.x(), o.position.y(), o.position.z()}},
                     {"yaw_deg", o.yaw_deg}});
  return truth;
}

// How many of the scenario's steps are at or before `t`.
int steps_done(const sp::Scenario& scenario, double t) {
  int n = 0;
  for (const sp::ScenarioStep& s : scenario.steps) n += s.t <= t ? 1 : 0;
  return n;
}

class RunCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "run"; }
  [[nodiscard]] std::string summary() const override {
    return "run a scenario (a construction episode): each frame rendered, perceived and fed to "
           "the world model; the KB after each step";
  }

  void declare(CLI::App& app) override {
    app.add_option("scenario", scenario_, "the scenario (YAML: docs/scenarios.md)")
        ->required()
        ->type_name("SCENARIO.yaml");
    add_rules_option(app, rules_,
                     "the rule files, instead of the scenario's (later ones override parameters "
                     "of earlier ones)");
    app.add_option("--seed", seed_, "the noise's seed, instead of the scenario's")->check(kCount);
    app.add_option("--rate", rate_hz_,
                   "frames per second of scenario time, instead of the "
                   "scenario's (0 < HZ <= 1000)")
        ->type_name("HZ")
        ->check(kFiniteNumber);
    app.add_option("--threshold", threshold_, "LINE-MOD's least similarity, 0..1")
        ->capture_default_str()
        ->check(kFiniteNumber);
    app.add_flag("--no-classifier", no_classifier_,
                 "LINE-MOD&HS alone names blocks: the segment classifier off (the paper's "
                 "perception)");
    app.add_flag("--json", json_,
                 "one JSON object per frame: replay's schema (step, t, objects, relations, in, "
                 "out) with frame, observations and the truth");
    app.add_option("--record", record_,
                   "write the observations perception made, as the stream `scenekb replay` reads")
        ->type_name("OBS.jsonl")
        ->check(kNotEmpty);
    app.add_option("--out", out_dir_,
                   "at each step: NNNN.png (the KB drawn on the image), NNNN.json (the KB), "
                   "NNNN.dot (its dependency graph); progress on stderr")
        ->type_name("DIR")
        ->check(kNotEmpty);
    CLI::Option* templates =
        app.add_option("--templates", templates_,
                       "LINE-MOD templates saved before, instead of training from the models")
            ->type_name("FILE.yml.gz");
    app.add_option("--explain", explain_,
                   "after the last frame, why this fact holds (or that it does not)")
        ->type_name("FACT");
    app.add_option("--save-templates", save_templates_, "save the templates trained")
        ->type_name("FILE.yml.gz")
        ->check(kNotEmpty)
        ->excludes(templates);
  }

  int run(Io& io) override {
    sp::EpisodeOptions options;
    options.perception.threshold = threshold_;
    options.perception.segment_classifier.enabled = !no_classifier_;
    require_valid(options.perception.validate(), {{"threshold", "--threshold"}}, io.err);
    if (rate_hz_ && !(*rate_hz_ > 0 && *rate_hz_ <= 1000)) {
      io.err << "scenekb: error: --rate must be within 0 < HZ <= 1000, not " << *rate_hz_ << "\n";
      return 2;
    }
    try {
      sp::Scenario scenario = sp::read_scenario(scenario_);
      if (int status = apply_overrides(scenario, io.err); status != 0) return status;
      std::vector<std::string> rules = rules_;
      if (rules.empty() && !scenario.rules_path.empty()) rules.push_back(scenario.rules_path);
      if (rules.empty()) {
        if (std::string found = default_rules_path(); !found.empty()) {
          rules.push_back(found);
        } else {
          io.err << "scenekb: error: no rule file: the scenario names none, and "
                    "rules/tabletop.yaml is not in the working directory, nor installed "
                    "beside this program\n";
          return 1;
        }
      }
      kb::WorldModel model(rules);
      if (int status = check_outputs(scenario, model, io.err); status != 0) return status;
      // The fact to explain is checked against the rules before any frame is rendered.
      if (explain_) {
        try {
          rules::check_ground_atom(*explain_, model.engine(), model.rule_set(), "<--explain>");
        } catch (const rules::QueryError& e) {
          io.err << e.formatted();
          return 2;
        }
      }
      if (!templates_.empty())
        options.recognizer = std::make_shared<const sp::LinemodRecognizer>(
            sp::LinemodRecognizer::load(templates_, scenario.models.models));
      sp::Episode episode(std::move(scenario), options);
      if (!save_templates_.empty() && episode.recognizer())
        episode.recognizer()->save(save_templates_);
      return run_episode(episode, model, io);
    } catch (const rules::InputError& e) {  // a file that cannot be read or used: located
      io.err << e.what();
      return 1;
    } catch (const engine::EngineError& e) {  // a resource limit of the world model
      io.err << scenario_ << ": error: the world model refused an observation: " << e.what()
             << "\n";
      return 1;
    } catch (const std::invalid_argument& e) {
      // A model file whose models give no templates (too small to see from the views), say.
      io.err << "scenekb: error: " << e.what() << "\n";
      return 1;
    }
  }

 private:
  // The command line's seed and rate, in place of the scenario's.
  int apply_overrides(sp::Scenario& scenario, std::ostream& err) const {
    if (seed_) {
      scenario.seed = *seed_;
      scenario.render.seed = *seed_;
    }
    if (rate_hz_) {
      scenario.rate_hz = *rate_hz_;
      if (scenario.end * scenario.rate_hz > 1e6) {
        err << "scenekb: error: --rate " << *rate_hz_ << " gives more than 10^6 frames over "
            << scenario.end << " s\n";
        return 2;
      }
    }
    return 0;
  }

  // 0, or 1 having said why an output cannot be written or would overwrite an input.
  int check_outputs(const sp::Scenario& scenario, const kb::WorldModel& model,
                    std::ostream& err) const {
    std::vector<std::pair<std::string, std::string>> inputs = {{"the scenario", scenario_},
                                                               {"the models", scenario.models_path},
                                                               {"--templates", templates_}};
    for (const std::string& f : model.rule_files()) inputs.emplace_back("a rule file", f);
    for (const std::string& f : scenario.models.meshes) inputs.emplace_back("a mesh", f);
    for (const auto& [flag, output] :
         {std::pair{"--record", record_}, std::pair{"--save-templates", save_templates_}}) {
      if (std::string problem = output_problem(output); !problem.empty()) {
        err << "scenekb: error: " << output << ": " << flag << " " << problem << "\n";
        return 1;
      }
      for (const auto& [what, input] : inputs) {
        if (!same_file(output, input)) continue;
        err << "scenekb: error: " << output << ": " << flag << " would overwrite an input (" << what
            << ")\n";
        return 1;
      }
    }
    if (same_file(record_, save_templates_)) {
      err << "scenekb: error: " << record_ << ": --record and --save-templates name one file\n";
      return 1;
    }
    if (!out_dir_.empty()) {
      if (std::string problem = output_directory_problem(out_dir_); !problem.empty()) {
        err << "scenekb: error: " << out_dir_ << ": --out " << problem << "\n";
        return 1;
      }
    }
    return 0;
  }

  int run_episode(sp::Episode& episode, kb::WorldModel& model, Io& io) const {
    const sp::Scenario& scenario = episode.scenario();
    std::ofstream record;
    if (!record_.empty()) {
      record.open(record_, std::ios::binary | std::ios::trunc);
      if (!record) {
        io.err << "scenekb: error: " << record_ << ": --record cannot be written\n";
        return 1;
      }
    }
    sp::EpisodeFrame frame;
    std::chrono::duration<double> render{0}, perceive{0}, world{0};
    while (episode.next(frame)) {
      const Clock::time_point start = Clock::now();
      const engine::ChangeSet changes = model.observe(frame.perceived.observations);
      world += Clock::now() - start;
      render += frame.render_time;
      perceive += frame.perceive_time;
      if (record.is_open()) {
        for (const kb::Observation& o : frame.perceived.observations)
          record << kb::write_observation(o) << "\n";
        if (!record) {
          io.err << "scenekb: error: " << record_ << ": cannot write the observations\n";
          return 1;
        }
      }
      const int step = frame.state.steps_done;
      const bool last = frame.index + 1 == episode.frame_count();
      const bool step_ends =
          last || steps_done(scenario, sp::frame_time(scenario, frame.index + 1)) != step;
      if (json_) {
        Json j;
        j["step"] = step;
        j["frame"] = frame.index;
        j["t"] = frame.t;
        j["observations"] = frame.perceived.observations.size();
        j["objects"] = kb::objects_json(model);
        j["relations"] = kb::relations_json(model);
        const ChangeText text = change_text(model, changes);
        j["in"] = text.in;
        j["out"] = text.out;
        j["truth"] = truth_json(frame.state);
        io.out << j.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
      } else if (step_ends) {
        print_step(scenario, frame, model, io.out);
      }
      if (!io.out) return 1;  // a closed pipe: the caller reports it
      if (step_ends && !out_dir_.empty()) {
        write_step_files(frame, model, step);
        const double frames = static_cast<double>(frame.index + 1);
        io.err << "scenekb run: step " << step << " of " << scenario.steps.size() << ", frame "
               << frame.index + 1 << " of " << episode.frame_count() << ", t=" << number(frame.t)
               << " s; per frame: render " << number(1e3 * render.count() / frames)
               << " ms, perceive " << number(1e3 * perceive.count() / frames) << " ms, world model "
               << number(1e3 * world.count() / frames) << " ms\n";
      }
    }
    if (explain_ && json_) {
      io.out << Json{{"explain", model.explain(*explain_)}}.dump() << "\n";
    } else if (explain_) {
      io.out << model.explain(*explain_);
    }
    return 0;
  }

  static void print_step(const sp::Scenario& scenario, const sp::EpisodeFrame& frame,
                         const kb::WorldModel& model, std::ostream& out) {
    const int step = frame.state.steps_done;
    out << "after step " << step << " of " << scenario.steps.size();
    if (step > 0)
      out << " (" << describe(scenario.steps[static_cast<std::size_t>(step - 1)]) << ")";
    out << ", frame " << frame.index << ", t=" << number(frame.t) << ":\n";
    out << "  truth:";
    if (frame.state.truth.empty()) out << " an empty table";
    for (const sp::PlacedObject& o : frame.state.truth)
      out << " " << o.name << (o.model.empty() ? "" : "=" + o.model) << "@" << point(o.position);
    out << "\n";
    print_kb(model, out);
  }

  void write_step_files(const sp::EpisodeFrame& frame, const kb::WorldModel& model,
                        int step) const {
    char stem[16];
    std::snprintf(stem, sizeof stem, "%04d", step);
    const std::filesystem::path base = std::filesystem::path(out_dir_) / stem;
    const std::string heading = "step " + std::to_string(step) + ", t=" + number(frame.t) + " s";
    sp::write_annotated(
        base.string() + ".png", frame.rendered.frame,
        kb_annotation(model, frame.rendered.camera, *frame.rendered.frame.intrinsics, heading));
    write_text(base.string() + ".json", model.to_json() + "\n");
    write_text(base.string() + ".dot", model.to_dot());
  }

  static void write_text(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f) throw sp::PerceptionError(path, "cannot be written");
  }

  std::string scenario_;
  std::vector<std::string> rules_;
  std::optional<std::uint64_t> seed_;
  std::optional<double> rate_hz_;
  double threshold_ = 0.95;
  bool json_ = false;
  bool no_classifier_ = false;
  std::string record_;
  std::string out_dir_;
  std::string templates_;
  std::string save_templates_;
  std::optional<std::string> explain_;
};

}  // namespace

std::unique_ptr<Command> run_command() { return std::make_unique<RunCommand>(); }

}  // namespace scenekb::cli
