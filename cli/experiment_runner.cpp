#include "experiment_runner.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <variant>

#include "scenekb/perception/episode.h"
#include "scenekb/perception/scenario.h"

namespace scenekb::cli {

namespace {

namespace sp = scenekb::perception;
namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f) throw std::runtime_error(path.string() + ": cannot be written");
}

bool is_tabletop_itself(const Trial& trial) {
  return trial.segmentation_exemption && trial.threshold == 0.95;
}

}  // namespace

std::string rule_variant_path(const Trial& trial, const TrialSetup& setup) {
  if (is_tabletop_itself(trial)) return setup.rules_path;
  char name[64];
  std::snprintf(name, sizeof name, "tabletop_%s_%.2f.yaml",
                trial.segmentation_exemption ? "exempt" : "not_exempt", trial.threshold);
  return (fs::path(setup.work_dir) / "rules" / name).string();
}

void write_rule_variant(const Trial& trial, const TrialSetup& setup) {
  if (is_tabletop_itself(trial)) return;
  std::string text = "version: 1\ninclude: " + fs::absolute(setup.rules_path).string() + "\n";
  if (trial.threshold != 0.95) {
    char param[64];
    std::snprintf(param, sizeof param, "params:\n  min_similarity: %.2f\n", trial.threshold);
    text += param;
  }
  if (!trial.segmentation_exemption)
    text += "updates:\n  segment_counts_as_detection:\n    disable: true\n";
  write_file(rule_variant_path(trial, setup), text);
}

namespace {

const sp::ObjectModel* model_named(const sp::Scenario& s, const std::string& name) {
  for (const sp::ObjectModel& m : s.models.models)
    if (m.name == name) return &m;
  return nullptr;
}

// Whether a recognition names a block where it is: within the match distance of a placed
// object of its type, colour and size.
bool true_recognition(const kb::Recognition& r, const sp::Scenario& s,
                      const std::vector<sp::PlacedObject>& truth) {
  for (const sp::PlacedObject& p : truth) {
    const sp::ObjectModel* m = model_named(s, p.model);
    if (m != nullptr && m->type == r.type && m->color == r.color && m->size == r.size &&
        (p.position - r.position).norm() < sp::ScoreOptions{}.match_distance)
      return true;
  }
  return false;
}

}  // namespace

TrialResult run_trial(const Trial& trial, const TrialSetup& setup) {
  TrialResult result;
  result.trial = trial;
  try {
    const fs::path scenario_path =
        fs::path(setup.work_dir) / "scenarios" / (trial.name() + ".yaml");
    write_file(scenario_path, trial.scenario);
    sp::Scenario scenario = sp::read_scenario(scenario_path.string());
    kb::WorldModel model(rule_variant_path(trial, setup));
    sp::EpisodeOptions options;
    options.perception.threshold = trial.threshold;
    options.perception.segment_classifier.enabled = trial.segment_classifier;
    options.recognizer = setup.recognizer;
    sp::Episode episode(std::move(scenario), options);
    const sp::Scenario& s = episode.scenario();
    sp::EpisodeFrame frame;
    int steps_measured = 0;
    while (episode.next(frame)) {
      model.observe(frame.perceived.observations);
      ++result.frames;
      const std::vector<sp::BlockSightings> seen =
          sp::sightings(frame.state.truth, s.models.models, frame.perceived.observations);
      for (std::size_t b = 0; b < seen.size(); ++b) {
        BlockEvidence& e = result.evidence[frame.state.truth[b].name];
        ++e.frames;
        e.in_segment += seen[b].in_segment ? 1 : 0;
        e.recognised += seen[b].recognised ? 1 : 0;
        e.recognised_right += seen[b].recognised_right ? 1 : 0;
        for (const std::string& source : seen[b].right_by) ++e.right_by[source];
      }
      for (const kb::Observation& o : frame.perceived.observations)
        if (const auto* r = std::get_if<kb::Recognition>(&o.what))
          result.false_recognitions += true_recognition(*r, s, frame.state.truth) ? 0 : 1;
      // The end of a step: the next frame is after another step (or there is none).
      const bool last = frame.index + 1 == episode.frame_count();
      const int done = frame.state.steps_done;
      const double next_t = sp::frame_time(s, frame.index + 1);
      const bool step_ends =
          done > steps_measured && (last || (static_cast<std::size_t>(done) < s.steps.size() &&
                                             s.steps[static_cast<std::size_t>(done)].t <= next_t));
      if (!step_ends) continue;
      StepMeasure m;
      for (int k = steps_measured; k < done; ++k) {
        const sp::ScenarioStep& step = s.steps[static_cast<std::size_t>(k)];
        if (const auto* p = std::get_if<sp::Place>(&step.what)) m.placed.push_back(p->object.name);
        if (const auto* r = std::get_if<sp::Remove>(&step.what)) m.removed.push_back(r->name);
      }
      for (const sp::PlacedObject& p : frame.state.truth) m.on_table.push_back(p.name);
      const std::vector<kb::ObjectState> objects = model.objects();
      m.score = sp::score_kb(frame.state.truth, s.models.models, objects);
      m.relations = model.relations();
      for (const sp::BlockMatch& b : m.score.blocks) {
        if (b.modelled || !b.kb_id) continue;
        for (const kb::ObjectState& o : objects)
          if (o.id == *b.kb_id && o.type != "unknown" && !o.type.empty()) ++m.clutter_named;
      }
      result.steps.push_back(std::move(m));
      steps_measured = done;
    }
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  return result;
}

}  // namespace scenekb::cli
