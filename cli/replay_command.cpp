#include "replay_command.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <vector>

#include "kb_text.h"
#include "option_flags.h"
#include "run_limits.h"
#include "scenekb/engine/syntax.h"
#include "scenekb/kb/json_export.h"
#include "scenekb/kb/observation_stream.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/rules/query.h"
#include "stream_input.h"
#include "validators.h"

namespace scenekb::cli {

namespace {

using Json = nlohmann::ordered_json;

const char* kind(const kb::Observation& o) {
  if (std::holds_alternative<kb::Recognition>(o.what)) return "recognition";
  if (std::holds_alternative<kb::Segment>(o.what)) return "segment";
  if (std::holds_alternative<kb::CameraPose>(o.what)) return "camera";
  return "tick";
}

void print_text(const kb::WorldModel& model, int step, const kb::Observation& o,
                const ChangeText& changes, std::ostream& os) {
  os << "step " << step << " t=" << engine::format_term(engine::Term::real(o.t), {}) << " "
     << kind(o) << ": " << changes.in.size() << " in, " << changes.out.size() << " out\n";
  for (const std::string& a : changes.in) os << "  +" << a << "\n";
  for (const std::string& a : changes.out) os << "  -" << a << "\n";
  print_kb(model, os);
}

std::string history_text(const kb::WorldModel& model, const std::string& id) {
  const std::vector<engine::UpdateRecord> records = model.history(id);
  std::string s = "history of " + id + ": " + std::to_string(records.size()) + " update" +
                  (records.size() == 1 ? "" : "s") + "\n";
  for (const engine::UpdateRecord& r : records) s += r.to_string();
  return s;
}

Json history_json(const kb::WorldModel& model, const std::string& id) {
  Json out = Json::array();
  for (const engine::UpdateRecord& r : model.history(id)) {
    Json j;
    j["update"] = r.update;
    j["alternative"] = r.alternative;
    j["at"] = r.location.to_string();
    j["event"] = r.event;
    j["source"] = r.event_source;
    if (r.time) j["t"] = *r.time;
    j["bindings"] = Json::object();
    for (const auto& [name, value] : r.bindings) j["bindings"][name] = value;
    if (!r.trigger_held.empty()) j["trigger_held"] = r.trigger_held;
    j["conditions"] = r.conditions;
    j["actions"] = r.actions;
    out.push_back(std::move(j));
  }
  return out;
}

// The ids whose ObjectState the change may have changed: the first argument of every fact
// that went in or out (ObjectState reads only facts about the object, with its id first).
std::set<std::string> touched(const kb::WorldModel& model, const engine::ChangeSet& changes) {
  std::set<std::string> ids;
  const engine::Engine& e = model.engine();
  for (engine::Change c : changes)
    if (!c.atom.args.empty() && c.atom.args[0].is_symbol())
      ids.insert(e.symbols().name(c.atom.args[0].as_symbol()));
  return ids;
}

// The objects that went: those whose `object(id)` fact went out.
std::vector<std::string> gone(const kb::WorldModel& model, const engine::ChangeSet& changes) {
  std::vector<std::string> ids;
  const engine::Engine& e = model.engine();
  for (engine::Change c : changes)
    if (!c.in && c.atom.args.size() == 1 && c.atom.args[0].is_symbol() &&
        e.predicate_name(c.atom.predicate) == "object")
      ids.push_back(e.symbols().name(c.atom.args[0].as_symbol()));
  std::sort(ids.begin(), ids.end());
  return ids;
}

// The exported relations that went in or out, as relation_json writes them.
void relation_changes(const kb::WorldModel& model, const engine::ChangeSet& changes, Json& in,
                      Json& out) {
  const std::vector<std::string> exported = model.exported();
  const engine::Engine& e = model.engine();
  std::vector<std::pair<kb::Relation, bool>> found;
  for (engine::Change c : changes) {
    const std::string& name = e.predicate_name(c.atom.predicate);
    if (std::find(exported.begin(), exported.end(), name) == exported.end()) continue;
    kb::Relation r{name, {}};
    for (engine::Term t : c.atom.args) {
      if (t.is_symbol()) {
        r.args.push_back(engine::Constant::symbol(e.symbols().name(t.as_symbol())));
      } else if (t.is_int()) {
        r.args.emplace_back(t.as_int());
      } else {
        r.args.emplace_back(t.as_float());
      }
    }
    found.emplace_back(std::move(r), c.in);
  }
  std::sort(found.begin(), found.end());
  for (const auto& [r, went_in] : found) (went_in ? in : out).push_back(kb::relation_json(r));
}

class ReplayCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "replay"; }
  [[nodiscard]] std::string summary() const override {
    return "run an observation stream (JSON lines) through a world model, step by step";
  }

  void declare(CLI::App& app) override {
    add_rules_option(app, rules_,
                     "the world model's rule files (later ones override "
                     "parameters of earlier ones)")
        ->required();
    app.add_option("stream", stream_, "the observations, one JSON object a line; - for stdin")
        ->required()
        ->type_name("STREAM");
    app.add_flag("--json", json_, "one JSON object per step: the KB after it");
    app.add_flag("--changes", changes_,
                 "with --json: what each step changed (objects, relations), not the whole KB")
        ->needs(app.get_option("--json"));
    limits_.declare_input(app, "a stream");
    app.add_option("--max-line-bytes", max_line_bytes_, "report and skip a longer line")
        ->capture_default_str()
        ->check(kCount);
    limits_.declare_engine(app);
    limits_.declare_explain_depth(app);
    CLI::Option* explain =
        app.add_option("--explain", explain_, "explain this fact ...")->type_name("FACT");
    CLI::Option* at = app.add_option("--at", at_, "... after this step (a line of the stream)")
                          ->type_name("STEP")
                          ->check(kPositiveCount);
    CLI::Option* why_not =
        app.add_option("--why-not", why_not_, "say which condition fails for this fact ...")
            ->type_name("FACT");
    why_not->needs(at);
    app.add_option("--history", history_,
                   "what updates did to this object (after --at STEP, or the last step)")
        ->type_name("ID");
    explain->needs(at);
  }

  int run(Io& io) override {
    if (at_ && !explain_ && !history_ && !why_not_) {
      io.err << "scenekb: error: --at needs --explain, --why-not or --history: there is nothing "
                "to show\n";
      return 2;
    }
    limits_.require_valid(io.err);
    require_valid(stream_options().validate(), {{"max_line_bytes", "--max-line-bytes"}}, io.err);
    std::unique_ptr<kb::WorldModel> model;
    try {
      model = std::make_unique<kb::WorldModel>(rules_, limits_.engine_options());
    } catch (const kb::RuleFileError& e) {
      io.err << e.what();
      return 1;
    }
    // The fact to explain is checked against the rules before the stream is read; it is
    // looked up, not interned, at its step (asking must not change what is asked about).
    for (const auto& [atom, flag] :
         {std::pair{&explain_, "<--explain>"}, {&why_not_, "<--why-not>"}}) {
      if (!*atom) continue;
      try {
        rules::check_ground_atom(**atom, model->engine(), model->rule_set(), flag);
      } catch (const rules::QueryError& e) {
        io.err << e.formatted();
        return 2;
      }
    }
    std::ifstream file;
    std::istream* in = open_stream(stream_, limits_.max_input_bytes, file, io.in, io.err);
    if (in == nullptr) return 1;
    return replay(*model, *in, io);
  }

 private:
  [[nodiscard]] kb::StreamOptions stream_options() const {
    kb::StreamOptions options;
    options.file = stream_ == "-" ? "<stdin>" : stream_;
    options.max_line_bytes = max_line_bytes_;
    return options;
  }

  int replay(kb::WorldModel& model, std::istream& in, Io& io) {
    const kb::StreamOptions stream_options = this->stream_options();
    bool explained = false;
    const StreamRun run =
        feed_stream(model, in, stream_options, limits_.max_input_bytes, io.err,
                    [&](int line, const kb::Observation& o, const engine::ChangeSet& changes) {
                      const bool here = at_ && *at_ == static_cast<std::size_t>(line);
                      const bool explain_here = (explain_ || why_not_) && here;
                      const bool history_here = history_ && here;
                      step(model, line, o, changes, explain_here, history_here, io.out);
                      explained = explained || explain_here || history_here;
                      return static_cast<bool>(io.out);  // a closed pipe: the caller reports it
                    });
    if (run.cut_short || run.stopped) return 1;
    if (history_ && !at_) {
      if (json_) {
        Json j;
        j["history"] = history_json(model, *history_);
        io.out << j.dump() << "\n";
      } else {
        io.out << history_text(model, *history_);
      }
    }
    if (at_ && !explained) {
      io.err << stream_options.file << ": error: --at " << *at_
             << ": no observation on that line, so nothing was explained\n";
      return 1;
    }
    // std::cin's buffer reports a failed read (a closed descriptor, say) only to stdio.
    if (in.bad() || (&in == &std::cin && std::ferror(stdin) != 0)) {
      io.err << stream_options.file << ": error: reading failed\n";
      return 1;
    }
    return run.skipped ? 1 : 0;
  }

  void step(const kb::WorldModel& model, int line, const kb::Observation& o,
            const engine::ChangeSet& changes, bool explain_here, bool history_here,
            std::ostream& out) const {
    const ChangeText text = change_text(model, changes);
    if (!json_) {
      print_text(model, line, o, text, out);
      if (explain_here && explain_) out << model.explain(*explain_);
      if (explain_here && why_not_) out << model.why_not(*why_not_);
      if (history_here) out << history_text(model, *history_);
      return;
    }
    Json j;
    j["step"] = line;
    j["t"] = o.t;
    if (changes_) {
      // Only what changed: the objects whose state the step may have changed (each whole),
      // those that went, and the relations that went in or out.
      Json objects = Json::array();
      for (const std::string& id : touched(model, changes))
        if (std::optional<kb::ObjectState> s = model.object(id))
          objects.push_back(kb::object_json(*s));
      j["objects"] = std::move(objects);
      j["removed"] = gone(model, changes);
      Json relations_in = Json::array();
      Json relations_out = Json::array();
      relation_changes(model, changes, relations_in, relations_out);
      j["relations_in"] = std::move(relations_in);
      j["relations_out"] = std::move(relations_out);
    } else {
      j["objects"] = kb::objects_json(model);
      j["relations"] = kb::relations_json(model);
    }
    j["in"] = text.in;
    j["out"] = text.out;
    if (explain_here && explain_) j["explain"] = model.explain(*explain_);
    if (explain_here && why_not_) j["why_not"] = model.why_not(*why_not_);
    if (history_here) j["history"] = history_json(model, *history_);
    out << j.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
  }

  std::vector<std::string> rules_;
  std::string stream_;
  bool json_ = false;
  bool changes_ = false;
  Limits limits_;
  std::size_t max_line_bytes_ = kb::StreamOptions{}.max_line_bytes;
  std::optional<std::string> explain_;
  std::optional<std::string> why_not_;
  std::optional<std::size_t> at_;
  std::optional<std::string> history_;
};

}  // namespace

std::unique_ptr<Command> replay_command() { return std::make_unique<ReplayCommand>(); }

}  // namespace scenekb::cli
