// scenekb check | eval | explain | why-not | graph.
#include "cli.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include "scenekb/engine/dependency_graph.h"
#include "scenekb/engine/engine.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/live_rules.h"
#include "scenekb/rules/rule_set.h"
#include "syntax.h"

namespace scenekb::cli {

namespace {

const WatchControl* watch_control_ = nullptr;  // set by run() for its duration

namespace internal = rules::internal;
using rules::Diagnostics;
using rules::LoadResult;
using rules::SourceTexts;

const char* const kUsage = R"(usage:
  scenekb check FILE...                      check rule files, report every problem
  scenekb eval --rules FILE --facts FACTS    print the facts that hold
               [--json] [--query 'on(?x, ?y)'] [--watch]
               --watch: reload the rules on every save, print what changed
  scenekb explain --rules FILE --facts FACTS 'ATOM'   why ATOM holds
  scenekb why-not --rules FILE --facts FACTS 'ATOM'   why ATOM does not hold
  scenekb graph --rules FILE --facts FACTS --dot      the dependency graph, as Graphviz DOT
--rules may be given several times: later files override parameters of earlier ones.
FACTS is YAML (facts: [...], events: [...]) or JSON lines ({"pred": ..., "args": [...]}).
)";

struct Options {
  std::string command;
  std::vector<std::string> rules;
  std::optional<std::string> facts;
  std::optional<std::string> query;
  bool json = false;
  bool dot = false;
  bool watch = false;
  std::vector<std::string> positional;
};

struct UsageError {
  std::string message;
};

Options parse_options(const std::vector<std::string>& args) {
  Options o;
  if (args.empty()) throw UsageError{"no command"};
  o.command = args[0];
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
      return args[++i];
    };
    if (a == "--rules") {
      o.rules.push_back(value());
    } else if (a == "--facts") {
      o.facts = value();
    } else if (a == "--query") {
      o.query = value();
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--dot") {
      o.dot = true;
    } else if (a == "--watch") {
      o.watch = true;
    } else if (a.size() > 1 && a[0] == '-' && a[1] == '-') {
      throw UsageError{"unknown option " + a};
    } else {
      o.positional.push_back(a);
    }
  }
  return o;
}

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string summary(const rules::RuleSet& set) {
  std::string files;
  for (const std::string& f : set.files()) files += (files.empty() ? "" : ", ") + f;
  return files + ": ok, " + plural(set.rules().size(), "rule") + ", " +
         plural(set.updates().size(), "update") + ", " + plural(set.params().size(), "param") +
         ", " + std::to_string(set.strata()) + (set.strata() == 1 ? " stratum" : " strata") + "\n";
}

int check(const Options& o, std::ostream& out, std::ostream& err) {
  if (o.positional.empty()) throw UsageError{"check needs at least one rule file"};
  LoadResult r = rules::load_rule_files(o.positional);
  err << rules::format(r.diagnostics, r.sources);
  if (!r.rules) return 1;
  out << summary(*r.rules);
  return 0;
}

// The rules and facts of eval/explain/why-not/graph, loaded into an engine.
// Not movable: `live` refers to `engine`.
struct Loaded {
  engine::Engine engine;
  rules::LiveRules live{engine};
};

std::unique_ptr<Loaded> load(const Options& o, std::ostream& err) {
  if (o.rules.empty()) throw UsageError{o.command + " needs --rules FILE"};
  if (!o.facts) throw UsageError{o.command + " needs --facts FACTS"};
  LoadResult r = rules::load_rule_files(o.rules);
  Diagnostics facts_diagnostics;
  SourceTexts& sources = r.sources;
  std::optional<rules::FactsFile> facts;
  if (auto text = read_text(*o.facts)) {
    sources.add(*o.facts, *text);
    facts = rules::parse_facts(*o.facts, *text, facts_diagnostics);
    if (r.rules) rules::check_facts(*facts, *r.rules, facts_diagnostics);
  } else {
    facts_diagnostics.error({*o.facts, 0, 0}, "cannot read facts file '" + *o.facts + "'");
  }
  facts_diagnostics.sort();
  r.diagnostics.append(facts_diagnostics);
  err << rules::format(r.diagnostics, sources);
  if (!r.rules || r.diagnostics.has_errors()) return nullptr;
  auto loaded = std::make_unique<Loaded>();
  rules::LiveRules::Result applied = loaded->live.apply(*r.rules);
  if (!applied.applied) {
    err << rules::format(applied.diagnostics, sources);
    return nullptr;
  }
  rules::apply_facts(*facts, loaded->engine);
  return loaded;
}

bool hidden(const engine::Engine& e, engine::FactId f) {
  // Auxiliary predicates the engine makes for negations (`__some:...`).
  return e.predicate_name(e.atom(f).predicate).starts_with("__");
}

// An atom written on the command line: a pattern over the engine's vocabulary.
struct CommandAtom {
  std::string predicate;
  std::vector<internal::Node> args;
};

std::optional<CommandAtom> parse_command_atom(const std::string& text, const engine::Engine& e,
                                              const rules::RuleSet* rules, const char* what,
                                              std::ostream& err) {
  internal::Text t{text, {"<" + std::string(what) + ">", 1, 1}, true};
  std::vector<internal::SyntaxError> errors;
  auto call = internal::parse_pattern(t, errors);
  if (!call) {
    Diagnostics d;
    for (const auto& x : errors) d.error(x.location, x.message, x.length);
    SourceTexts s;
    s.add(t.location.file, text);
    err << rules::format(d, s);
    return std::nullopt;
  }
  auto id = e.find_predicate(call->name);
  if (!id) {
    // Every predicate the rules know, whether or not some fact of it holds now.
    std::vector<std::string> names;
    if (rules != nullptr) {
      for (const rules::PredicateInfo& p : rules->predicates()) names.push_back(p.name);
    }
    err << "<" << what << ">: error: unknown predicate '" << call->name << "'"
        << rules::suggestion(call->name, names) << "\n";
    return std::nullopt;
  }
  if (e.arity(*id) != static_cast<int>(call->args.size())) {
    err << "<" << what << ">: error: '" << call->name << "' takes " << e.arity(*id)
        << " arguments, not " << call->args.size() << "\n";
    return std::nullopt;
  }
  return CommandAtom{call->name, call->args};
}

// A ground atom; false (and a message) if an argument is not a value.
std::optional<engine::Atom> ground(const CommandAtom& a, engine::Engine& e, std::ostream& err) {
  engine::Atom out;
  out.predicate = *e.find_predicate(a.predicate);
  for (const internal::Node& n : a.args) {
    switch (n.kind) {
      case internal::Node::Kind::kInt:
        out.args.push_back(engine::Term::integer(n.int_value));
        break;
      case internal::Node::Kind::kFloat:
        out.args.push_back(engine::Term::real(n.float_value));
        break;
      case internal::Node::Kind::kSymbol:
      case internal::Node::Kind::kString:
        out.args.push_back(e.symbol(n.name));
        break;
      default:
        err << "error: '" << internal::to_text(n) << "' is not a value: give a ground atom such as "
            << "on(b3, b2)\n";
        return std::nullopt;
    }
  }
  return out;
}

// Does the atom match the query pattern (constants equal, a variable the same everywhere)?
bool matches_atom(const engine::Engine& e, engine::AtomView a, const CommandAtom& q) {
  if (e.predicate_name(a.predicate) != q.predicate) return false;
  std::map<std::string, engine::Term> bound;
  for (std::size_t i = 0; i < q.args.size(); ++i) {
    const internal::Node& n = q.args[i];
    const engine::Term& t = a.args[i];
    switch (n.kind) {
      case internal::Node::Kind::kWildcard:
        break;
      case internal::Node::Kind::kVariable: {
        auto [it, fresh] = bound.emplace(n.name, t);
        if (!fresh && !(it->second == t)) return false;
        break;
      }
      case internal::Node::Kind::kInt:
        if (!t.is_number() || t.to_double() != static_cast<double>(n.int_value)) return false;
        break;
      case internal::Node::Kind::kFloat:
        if (!t.is_number() || t.to_double() != n.float_value) return false;
        break;
      case internal::Node::Kind::kSymbol:
      case internal::Node::Kind::kString:
        if (!t.is_symbol() || e.symbols().name(t.as_symbol()) != n.name) return false;
        break;
      default:
        return false;
    }
  }
  return true;
}

bool matches(const engine::Engine& e, engine::FactId f, const CommandAtom& q) {
  return matches_atom(e, e.atom(f), q);
}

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

// The rule files to watch: those named, and what they include (as of the last good load).
std::vector<std::string> watched(const Options& o, const rules::LiveRules& live) {
  std::vector<std::string> files = o.rules;
  if (live.current() != nullptr) {
    for (const std::string& f : live.current()->files()) {
      if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
    }
  }
  return files;
}

// `eval --watch`: reloads the rules whenever a rule file changes and prints each reload's
// change set (`+ fact` / `- fact`, or JSON lines with "change": "+" or "-"), or its
// diagnostics, in which case the rules in effect stay.
void watch(const Options& o, Loaded& l, const std::optional<CommandAtom>& query, std::ostream& out,
           std::ostream& err) {
  const WatchControl defaults;
  const WatchControl& control = watch_control_ != nullptr ? *watch_control_ : defaults;
  auto seen = stamps(watched(o, l.live));
  for (int tick = 1; !control.keep_watching || control.keep_watching(tick); ++tick) {
    std::this_thread::sleep_for(control.interval);
    auto now = stamps(watched(o, l.live));
    if (now == seen) continue;
    seen = now;
    rules::LiveRules::Result r = l.live.load(o.rules);
    err << rules::format(r.diagnostics, r.sources);
    if (!r.applied) {
      err << "reload refused: the rules in effect are unchanged\n";
      continue;
    }
    std::vector<std::string> lines;
    for (const engine::Change c : r.changes) {
      const engine::Engine& e = l.engine;
      if (e.predicate_name(c.atom.predicate).starts_with("__")) continue;
      if (query && !matches_atom(e, c.atom, *query)) continue;
      if (o.json) {
        std::string j = rules::to_json_line(e, c.atom);
        j.insert(j.size() - 1, std::string(", \"change\": \"") + (c.in ? "+" : "-") + "\"");
        lines.push_back(j);
      } else {
        lines.push_back(std::string(c.in ? "+ " : "- ") + e.format(c.atom));
      }
    }
    std::sort(lines.begin(), lines.end());
    out << "reload: " << r.added.size() << " added, " << r.replaced.size() << " changed, "
        << r.removed.size() << " removed, " << lines.size() << " facts changed\n";
    for (const std::string& s : lines) out << s << "\n";
    out.flush();
  }
}

int eval(const Options& o, std::ostream& out, std::ostream& err) {
  std::unique_ptr<Loaded> l = load(o, err);
  if (!l) return 1;
  engine::Engine& e = l->engine;
  std::optional<CommandAtom> query;
  if (o.query) {
    query = parse_command_atom(*o.query, e, l->live.current(), "query", err);
    if (!query) return 1;
  }
  std::vector<std::string> lines;
  for (engine::FactId f : e.facts()) {
    if (hidden(e, f) || (query && !matches(e, f, *query))) continue;
    lines.push_back(o.json ? rules::to_json_line(e, e.atom(f)) : e.format(e.atom(f)));
  }
  std::sort(lines.begin(), lines.end());
  for (const std::string& s : lines) out << s << "\n";
  out.flush();
  if (o.watch) watch(o, *l, query, out, err);
  return 0;
}

int explain_or_why_not(const Options& o, bool explain, std::ostream& out, std::ostream& err) {
  if (o.positional.size() != 1) throw UsageError{o.command + " needs one atom, e.g. 'on(b3, b2)'"};
  std::unique_ptr<Loaded> l = load(o, err);
  if (!l) return 1;
  engine::Engine& e = l->engine;
  auto parsed = parse_command_atom(o.positional[0], e, l->live.current(), "atom", err);
  if (!parsed) return 1;
  auto atom = ground(*parsed, e, err);
  if (!atom) return 1;
  if (!explain) {
    out << e.why_not(*atom).to_string();
    return 0;
  }
  auto f = e.find(*atom);
  if (!f || !e.is_in(*f)) {
    out << e.format(*atom) << " does not hold; 'scenekb why-not' says which condition fails\n";
    return 1;
  }
  out << e.explain(*f).to_string();
  return 0;
}

int graph(const Options& o, std::ostream& out, std::ostream& err) {
  if (!o.dot) throw UsageError{"graph writes Graphviz DOT: add --dot"};
  std::unique_ptr<Loaded> l = load(o, err);
  if (!l) return 1;
  out << engine::to_dot(l->engine.dependency_graph());
  return 0;
}

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        const WatchControl* watch) {
  watch_control_ = watch;
  try {
    const Options o = parse_options(args);
    if (o.command == "check") return check(o, out, err);
    if (o.command == "eval") return eval(o, out, err);
    if (o.command == "explain") return explain_or_why_not(o, true, out, err);
    if (o.command == "why-not") return explain_or_why_not(o, false, out, err);
    if (o.command == "graph") return graph(o, out, err);
    if (o.command == "help" || o.command == "--help" || o.command == "-h") {
      out << kUsage;
      return 0;
    }
    throw UsageError{
        "unknown command '" + o.command + "'" +
        rules::suggestion(o.command, {"check", "eval", "explain", "why-not", "graph"})};
  } catch (const UsageError& e) {
    err << "scenekb: " << e.message << "\n" << kUsage;
    return 2;
  } catch (const engine::EngineError& e) {
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace scenekb::cli
