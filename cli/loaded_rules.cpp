#include "loaded_rules.h"

#include <map>
#include <ostream>

#include "scenekb/kb/builtins.h"

namespace scenekb::cli {

namespace {

// `engine`, with the domain's functions registered (before any rule is compiled into it).
engine::Engine& with_domain(engine::Engine& engine) {
  kb::add_geometry(engine.builtins());
  return engine;
}

// Runtime issues (a test that divided by zero, an action whose value was not a number) as
// warnings at the condition's location, each distinct one once with how often it happened.
void report_runtime_issues(const engine::Engine& e, const rules::SourceTexts& sources,
                           std::ostream& err) {
  std::map<std::pair<std::string, std::string>, std::pair<const engine::RuntimeIssue*, std::size_t>>
      seen;
  std::vector<std::pair<std::string, std::string>> order;
  for (const engine::RuntimeIssue& issue : e.runtime_issues()) {
    auto key = std::make_pair(issue.location.to_string(), issue.rule + ": " + issue.message);
    auto [it, fresh] = seen.emplace(key, std::make_pair(&issue, 0));
    ++it->second.second;
    if (fresh) order.push_back(key);
  }
  if (order.empty()) return;
  rules::Diagnostics d;
  for (const auto& key : order) {
    const auto& [issue, count] = seen.at(key);
    d.warning(issue->location, "in '" + issue->rule + "': " + issue->message +
                                   (count > 1 ? " (" + std::to_string(count) + " times)" : ""));
  }
  if (e.runtime_issues_dropped() > 0) {
    d.note(std::to_string(e.runtime_issues_dropped()) + " more runtime issues were not kept");
  }
  d.sort();
  err << rules::format(d, sources);
}

}  // namespace

const engine::Builtins& domain_builtins() {
  static const engine::Builtins kBuiltins = [] {
    engine::Builtins b;
    kb::add_geometry(b);
    return b;
  }();
  return kBuiltins;
}

rules::LoadOptions load_options(const Limits& limits) {
  rules::LoadOptions options;
  options.max_file_bytes = limits.max_input_bytes;
  options.builtins = &domain_builtins();
  return options;
}

LoadedRules::LoadedRules(const Limits& limits)
    : limits_(limits),
      engine_(limits.engine_options()),
      live_(with_domain(engine_), load_options(limits)) {}

bool LoadedRules::read(const std::vector<std::string>& rule_files, const std::string& facts_file,
                       std::ostream& err) {
  rules::LoadResult r = rules::load_rule_files(rule_files, load_options(limits_));
  // The facts' text is kept only while their diagnostics are printed.
  rules::Diagnostics facts_diagnostics;
  facts_file_ = facts_file;
  if (facts_file.empty()) {
    facts_ = rules::FactsFile{};  // `check --plan` without facts: the rules alone
  } else {
    facts_ = rules::read_facts_file(facts_file, limits_.max_input_bytes,
                                    r.rules ? &*r.rules : nullptr, facts_diagnostics, r.sources);
  }
  facts_diagnostics.sort();
  r.diagnostics.append(facts_diagnostics);
  err << rules::format(r.diagnostics, r.sources);
  r.sources.remove(facts_file);
  sources_ = std::move(r.sources);
  if (!r.rules || r.diagnostics.has_errors() || !facts_) return false;
  rules::LiveRules::Result applied = live_.apply(*r.rules);
  if (!applied.applied) {
    err << rules::format(applied.diagnostics, sources_);
    return false;
  }
  return true;
}

bool LoadedRules::apply_facts(std::ostream& err) {
  try {
    rules::apply_facts(std::move(*facts_), engine_);
    facts_.reset();
  } catch (const engine::ResourceLimitError& e) {
    rules::Diagnostics d;
    d.error(e.location(), e.detail());
    if (e.limit() == "max_facts" || e.limit() == "max_justifications") {
      d.note(std::string("raise the limit with --") +
             (e.limit() == "max_facts" ? "max-facts" : "max-justifications") + " if this is meant");
    }
    err << rules::format(d, sources_);
    return false;
  } catch (const engine::EngineError& e) {
    rules::Diagnostics d;
    d.error(e.location().known() ? e.location() : engine::SourceLocation{facts_file_, 0, 0},
            e.detail());
    err << rules::format(d, sources_);
    return false;
  }
  report_runtime_issues(engine_, sources_, err);
  return true;
}

}  // namespace scenekb::cli
