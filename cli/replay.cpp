// `scenekb replay`: observation lines → WorldModel::observe → the step's change set and KB.
#include "replay.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <vector>

#include "scenekb/kb/observation_stream.h"
#include "scenekb/kb/world_model.h"

namespace scenekb::cli {

namespace {

const char* kind(const kb::Observation& o) {
  if (std::holds_alternative<kb::Recognition>(o.what)) return "recognition";
  if (std::holds_alternative<kb::Segment>(o.what)) return "segment";
  if (std::holds_alternative<kb::CameraPose>(o.what)) return "camera";
  return "tick";
}

// The change set as sorted atom strings, IN and OUT apart.
void split(const kb::WorldModel& model, const engine::ChangeSet& changes,
           std::vector<std::string>& in, std::vector<std::string>& out) {
  for (engine::Change c : changes) (c.in ? in : out).push_back(model.engine().format(c.atom));
  std::sort(in.begin(), in.end());
  std::sort(out.begin(), out.end());
}

std::string relation_text(const std::vector<std::string>& r) {
  std::string s = r.front() + "(";
  for (std::size_t i = 1; i < r.size(); ++i) s += (i > 1 ? ", " : "") + r[i];
  return s + ")";
}

void print_text(const kb::WorldModel& model, int step, const kb::Observation& o,
                const std::vector<std::string>& in, const std::vector<std::string>& out,
                std::ostream& os) {
  os << "step " << step << " t=" << engine::format_term(engine::Term::real(o.t), {}) << " "
     << kind(o) << ": " << in.size() << " in, " << out.size() << " out\n";
  for (const std::string& a : in) os << "  +" << a << "\n";
  for (const std::string& a : out) os << "  -" << a << "\n";
  for (const kb::ObjectState& s : model.objects()) {
    os << "  " << s.id << " " << (s.type.empty() ? "?" : s.type) << " "
       << (s.color.empty() ? "?" : s.color) << " " << (s.size.empty() ? "?" : s.size)
       << " confidence " << engine::format_term(engine::Term::real(s.confidence), {})
       << (s.in_scene ? " in scene" : " remembered") << (s.in_view ? ", in view" : "") << "\n";
  }
  std::string relations;
  for (const std::vector<std::string>& r : model.relations()) {
    relations += (relations.empty() ? "" : " ") + relation_text(r);
  }
  os << "  relations: " << (relations.empty() ? "none" : relations) << "\n";
}

// An atom that does not parse is the command line's fault: reported, and replay stops.
struct BadAtom {};

std::string explain(const kb::WorldModel& model, const std::string& atom) {
  try {
    return model.explain(atom);
  } catch (const engine::ParseError&) {
    throw BadAtom{};
  } catch (const engine::ArityError&) {
    throw BadAtom{};
  }
}

std::string history_text(const kb::WorldModel& model, const std::string& id) {
  const std::vector<engine::UpdateRecord> records = model.history(id);
  std::string s = "history of " + id + ": " + std::to_string(records.size()) + " update" +
                  (records.size() == 1 ? "" : "s") + "\n";
  for (const engine::UpdateRecord& r : records) s += r.to_string();
  return s;
}

nlohmann::ordered_json history_json(const kb::WorldModel& model, const std::string& id) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const engine::UpdateRecord& r : model.history(id)) {
    nlohmann::ordered_json j;
    j["update"] = r.update;
    j["alternative"] = r.alternative;
    j["at"] = r.location.to_string();
    j["event"] = r.event;
    j["source"] = r.event_source;
    if (r.time) j["t"] = *r.time;
    j["bindings"] = nlohmann::ordered_json::object();
    for (const auto& [name, value] : r.bindings) j["bindings"][name] = value;
    j["conditions"] = r.conditions;
    j["actions"] = r.actions;
    out.push_back(std::move(j));
  }
  return out;
}

int replay_steps(const ReplayOptions& options, std::ostream& out, std::ostream& err) {
  engine::EngineOptions engine_options;
  if (options.max_facts > 0) engine_options.max_facts = options.max_facts;
  if (options.max_justifications > 0)
    engine_options.max_justifications = options.max_justifications;
  if (options.explain_depth > 0) engine_options.explain_depth = options.explain_depth;
  std::unique_ptr<kb::WorldModel> model;
  try {
    model = std::make_unique<kb::WorldModel>(options.rules, engine_options);
  } catch (const kb::RuleFileError& e) {
    err << e.what();
    return 1;
  }
  // A regular file of bounded size: a directory, /dev/zero or a FIFO that never ends would
  // otherwise hang the replay or exhaust memory in a line that never ends.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.stream, ec)) {
    err << options.stream << ": error: not a regular file, so not an observation stream\n";
    return 1;
  }
  if (const auto size = std::filesystem::file_size(options.stream, ec);
      !ec && size > options.max_input_bytes) {
    err << options.stream << ": error: " << size << " bytes, more than --max-input-bytes ("
        << options.max_input_bytes << ")\n";
    return 1;
  }
  std::ifstream in(options.stream);
  if (!in) {
    err << options.stream << ": error: cannot read the observation stream\n";
    return 1;
  }
  kb::ObservationReader reader;
  bool skipped = false;
  bool explained = false;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::vector<kb::StreamProblem> problems;
    std::optional<kb::Observation> o = reader.read_line(text, line, problems);
    for (const kb::StreamProblem& p : problems) {
      err << options.stream << ":" << p.line << ":" << std::max(p.column, 1)
          << ": error: " << p.message << " (line skipped)\n";
      skipped = true;
    }
    if (!o) continue;
    engine::ChangeSet changes;
    try {
      changes = model->observe(*o);
    } catch (const engine::EngineError& e) {
      err << options.stream << ":" << line << ":1: error: " << e.detail() << " (line skipped)\n";
      skipped = true;
      continue;
    }
    std::vector<std::string> in_atoms;
    std::vector<std::string> out_atoms;
    split(*model, changes, in_atoms, out_atoms);
    const bool explain_here = options.explain && options.at && *options.at == line;
    const bool history_here = options.history && options.at && *options.at == line;
    if (options.json) {
      nlohmann::ordered_json step = nlohmann::ordered_json::parse(model->to_json());
      nlohmann::ordered_json j;
      j["step"] = line;
      j["t"] = o->t;
      j["objects"] = step["objects"];
      j["relations"] = step["relations"];
      j["in"] = in_atoms;
      j["out"] = out_atoms;
      if (explain_here) j["explain"] = explain(*model, *options.explain);
      if (history_here) j["history"] = history_json(*model, *options.history);
      out << j.dump() << "\n";
    } else {
      print_text(*model, line, *o, in_atoms, out_atoms, out);
      if (explain_here) out << explain(*model, *options.explain);
      if (history_here) out << history_text(*model, *options.history);
    }
    explained = explained || explain_here || history_here;
  }
  if (options.history && !options.at) {
    if (options.json) {
      nlohmann::ordered_json j;
      j["history"] = history_json(*model, *options.history);
      out << j.dump() << "\n";
    } else {
      out << history_text(*model, *options.history);
    }
  }
  if (options.at && !explained) {
    err << options.stream << ": error: --at " << options.at.value_or(0)
        << ": no observation on that line, so nothing was explained\n";
    return 1;
  }
  if (in.bad()) {
    err << options.stream << ": error: reading failed\n";
    return 1;
  }
  return skipped ? 1 : 0;
}

}  // namespace

int replay(const ReplayOptions& options, std::ostream& out, std::ostream& err) {
  if (options.at && !options.explain && !options.history) {
    err << "scenekb: error: --at needs --explain or --history: there is nothing to show\n";
    return 2;
  }
  try {
    return replay_steps(options, out, err);
  } catch (const BadAtom&) {
    err << "scenekb: error: --explain '" << *options.explain << "' is not a fact such as "
        << "'on(obj2, obj1)'\n";
    return 2;
  }
}

}  // namespace scenekb::cli
