#include "eval_command.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <thread>

#include "loaded_rules.h"
#include "rule_inputs.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/query.h"

namespace scenekb::cli {

namespace {

// What identifies a file's version: its modification time and size (either changes on save).
using Stamp = std::pair<std::filesystem::file_time_type, std::uintmax_t>;

std::map<std::string, Stamp> stamps(const std::vector<std::string>& files) {
  std::map<std::string, Stamp> out;
  for (const std::string& f : files) {
    std::error_code ec;
    const auto time = std::filesystem::last_write_time(f, ec);
    const auto size = std::filesystem::file_size(f, ec);
    out[f] = ec ? Stamp{} : Stamp{time, size};
  }
  return out;
}

class EvalCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "eval"; }
  [[nodiscard]] std::string summary() const override { return "print the facts that hold"; }
  void declare(CLI::App& app) override {
    inputs_.declare(app);
    app.add_flag("--json", json_, "one JSON object per fact, as facts files read them");
    app.add_option("--query", query_text_, "only facts matching a pattern such as 'on(?x, b1)'")
        ->type_name("PATTERN");
    app.add_flag("--watch", watch_, "reload the rules on every save, print what changed");
  }

  int run(Io& io) override {
    inputs_.limits.require_valid(io.err);
    LoadedRules loaded(inputs_.limits);
    if (!loaded.read(inputs_.rules, inputs_.facts, io.err)) return 1;
    engine::Engine& e = loaded.engine();
    if (query_text_) query_ = parse_query(*query_text_, loaded, io.err);
    if (!loaded.apply_facts(io.err)) return 1;
    std::vector<std::string> lines;
    for (engine::FactId f : e.facts()) {
      if (query_ && !query_->matches(e, e.atom(f))) continue;
      lines.push_back(json_ ? rules::to_json_line(e, e.atom(f)) : e.format(e.atom(f)));
    }
    std::sort(lines.begin(), lines.end());
    for (const std::string& s : lines) io.out << s << "\n";
    if (!written(io.out, io.err)) return 1;
    if (watch_) return watch(loaded, io);
    return 0;
  }

 private:
  // The rule files to watch: those named, and what they include (as of the last good load).
  std::vector<std::string> watched(const rules::LiveRules& live) const {
    std::vector<std::string> files = inputs_.rules;
    if (live.current() != nullptr) {
      for (const std::string& f : live.current()->files()) {
        if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
      }
    }
    return files;
  }

  // Reloads the rules whenever a rule file changes and prints each reload's change set
  // (`+ fact` / `- fact`, or JSON lines with "change": "+" or "-"), or its diagnostics, in
  // which case the rules in effect stay.
  int watch(LoadedRules& loaded, Io& io) {
    const WatchControl defaults;
    const WatchControl& control = io.watch != nullptr ? *io.watch : defaults;
    auto seen = stamps(watched(loaded.live()));
    for (int tick = 1; !control.keep_watching || control.keep_watching(tick); ++tick) {
      std::this_thread::sleep_for(control.interval);
      auto now = stamps(watched(loaded.live()));
      if (now == seen) continue;
      seen = now;
      rules::LiveRules::Result r = loaded.live().load(inputs_.rules);
      io.err << rules::format(r.diagnostics, r.sources);
      if (!r.applied) {
        io.err << "reload refused: the rules in effect are unchanged\n";
        continue;
      }
      const engine::Engine& e = loaded.engine();
      std::vector<std::string> lines;
      for (const engine::Change c : r.changes) {
        if (query_ && !query_->matches(e, c.atom)) continue;
        if (json_) {
          std::string j = rules::to_json_line(e, c.atom);
          j.insert(j.size() - 1, std::string(", \"change\": \"") + (c.in ? "+" : "-") + "\"");
          lines.push_back(j);
        } else {
          lines.push_back(std::string(c.in ? "+ " : "- ") + e.format(c.atom));
        }
      }
      std::sort(lines.begin(), lines.end());
      io.out << "reload: " << r.added.size() << " added, " << r.replaced.size() << " changed, "
             << r.removed.size() << " removed, " << lines.size() << " facts changed\n";
      for (const std::string& s : lines) io.out << s << "\n";
      if (!written(io.out, io.err)) return 1;
    }
    return 0;
  }

  RuleInputs inputs_;
  bool json_ = false;
  bool watch_ = false;
  std::optional<std::string> query_text_;
  std::optional<rules::Query> query_;
};

}  // namespace

std::unique_ptr<Command> eval_command() { return std::make_unique<EvalCommand>(); }

}  // namespace scenekb::cli
