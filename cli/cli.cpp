// scenekb check | eval | explain | why-not | graph. Arguments are parsed with CLI11 (typed
// options, generated help, a usage error for anything it does not know); the commands work
// on the rules library.
//
// Exit status: 0 success; 1 a problem with the files (or explain of an atom that does not
// hold, or output that could not be written); 2 a wrong command line, including an atom or
// query that does not parse or names what the rules do not know.
#include "cli.h"
#include "perceive.h"
#include "replay.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <ostream>
#include <string>
#include <thread>

#include "read_file.h"
#include "scenekb/engine/dependency_graph.h"
#include "scenekb/engine/engine.h"
#include "scenekb/kb/builtins.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/live_rules.h"
#include "scenekb/rules/rule_set.h"
#include "syntax.h"
#include "validators.h"

namespace scenekb::cli {

namespace {

namespace internal = rules::internal;
using rules::Diagnostics;
using rules::LoadResult;
using rules::SourceTexts;

struct Options {
  std::vector<std::string> files;  // check
  ReplayOptions replay;
  PerceiveOptions perceive;
  std::vector<std::string> rules;
  std::string facts;
  std::optional<std::string> query;
  std::string atom;  // explain, why-not
  bool json = false;
  bool dot = false;
  bool watch = false;
  std::size_t explain_depth = engine::EngineOptions{}.explain_depth;
  std::size_t max_facts = engine::EngineOptions{}.max_facts;
  std::size_t max_justifications = engine::EngineOptions{}.max_justifications;
  std::size_t max_input_bytes = std::size_t{1} << 30;
};

// A command-line argument that is wrong in substance (an atom that does not parse, a query
// naming an unknown predicate): already reported, exit 2.
struct CommandLineError {};

const WatchControl* watch_control_ = nullptr;  // set by run() for its duration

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

// The functions rule files may call: the core ones and the tabletop domain's geometry.
const engine::Builtins& domain_builtins() {
  static const engine::Builtins builtins = [] {
    engine::Builtins b;
    kb::add_geometry(b);
    return b;
  }();
  return builtins;
}

// `engine`, with the domain's functions registered (before any rule is compiled into it).
engine::Engine& with_domain(engine::Engine& engine) {
  kb::add_geometry(engine.builtins());
  return engine;
}

rules::LoadOptions load_options(const Options& o) {
  rules::LoadOptions options;
  options.max_file_bytes = o.max_input_bytes;
  options.builtins = &domain_builtins();
  return options;
}

int check(const Options& o, std::ostream& out, std::ostream& err) {
  LoadResult r = rules::load_rule_files(o.files, load_options(o));
  err << rules::format(r.diagnostics, r.sources);
  if (!r.rules) return 1;
  out << summary(*r.rules);
  return 0;
}

// The rules and facts of eval/explain/why-not/graph, loaded into an engine.
// Not movable: `live` refers to `engine`.
struct Loaded {
  explicit Loaded(const Options& o)
      : engine([&] {
          engine::EngineOptions options;
          options.max_facts = o.max_facts;
          options.max_justifications = o.max_justifications;
          options.explain_depth = o.explain_depth;
          return options;
        }()),
        live(with_domain(engine), load_options(o)) {}
  engine::Engine engine;
  rules::LiveRules live;
  SourceTexts sources;
};

// Runtime issues (a test that divided by zero, an action whose value was not a number) as
// warnings at the condition's location, each distinct one once with how often it happened.
void report_runtime_issues(const engine::Engine& e, const SourceTexts& sources, std::ostream& err) {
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
  Diagnostics d;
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

std::unique_ptr<Loaded> load(const Options& o, std::ostream& err) {
  auto loaded = std::make_unique<Loaded>(o);
  LoadResult r = rules::load_rule_files(o.rules, load_options(o));
  Diagnostics facts_diagnostics;
  SourceTexts& sources = r.sources;
  std::optional<rules::FactsFile> facts;
  {
    // The facts' text is needed for their diagnostics only; it goes before the engine fills.
    internal::FileText text = internal::read_file(o.facts, o.max_input_bytes);
    if (text.text) {
      facts = rules::parse_facts(o.facts, *text.text, facts_diagnostics);
      if (r.rules) rules::check_facts(*facts, *r.rules, facts_diagnostics);
      if (!facts_diagnostics.empty()) sources.add(o.facts, std::move(*text.text));
    } else {
      facts_diagnostics.error({o.facts, 0, 0},
                              "cannot read facts file '" + o.facts + "': " + text.error);
    }
    facts_diagnostics.sort();
    r.diagnostics.append(facts_diagnostics);
    err << rules::format(r.diagnostics, sources);
    sources.remove(o.facts);
  }
  if (!r.rules || r.diagnostics.has_errors()) return nullptr;
  rules::LiveRules::Result applied = loaded->live.apply(*r.rules);
  if (!applied.applied) {
    err << rules::format(applied.diagnostics, sources);
    return nullptr;
  }
  try {
    rules::apply_facts(std::move(*facts), loaded->engine);
  } catch (const engine::ResourceLimitError& e) {
    Diagnostics d;
    d.error(e.location(), e.detail());
    if (e.limit() == "max_facts" || e.limit() == "max_justifications") {
      d.note(std::string("raise the limit with --") +
             (e.limit() == "max_facts" ? "max-facts" : "max-justifications") + " if this is meant");
    }
    err << rules::format(d, sources);
    return nullptr;
  } catch (const engine::EngineError& e) {
    Diagnostics d;
    d.error(e.location().known() ? e.location() : engine::SourceLocation{o.facts, 0, 0},
            e.detail());
    err << rules::format(d, sources);
    return nullptr;
  }
  report_runtime_issues(loaded->engine, sources, err);
  loaded->sources = std::move(sources);
  return loaded;
}

// An atom written on the command line: a pattern over the engine's vocabulary.
struct CommandAtom {
  std::string predicate;
  std::vector<internal::Node> args;
};

// Reports `message` at `at` inside the command-line text `what`, with a caret, and gives up.
[[noreturn]] void command_line_error(const std::string& what, const std::string& text,
                                     engine::SourceLocation at, const std::string& message,
                                     std::size_t length, std::ostream& err) {
  Diagnostics d;
  d.error(std::move(at), message, length);
  SourceTexts s;
  s.add("<" + what + ">", text);
  err << rules::format(d, s);
  throw CommandLineError{};
}

// `values_only`: an atom to explain (values); otherwise a query (values, variables, _).
CommandAtom parse_command_atom(const std::string& text, const engine::Engine& e,
                               const rules::RuleSet* rules, const char* what, bool values_only,
                               std::ostream& err) {
  internal::Text t{text, {"<" + std::string(what) + ">", 1, 1}, true};
  std::vector<internal::SyntaxError> errors;
  auto call = internal::parse_pattern(t, errors);
  if (!call) {
    const internal::SyntaxError& x = errors.front();
    command_line_error(what, text, x.location, x.message, x.length, err);
  }
  auto id = e.find_predicate(call->name);
  if (!id) {
    // Every predicate the rules know, whether or not some fact of it holds now.
    std::vector<std::string> names;
    if (rules != nullptr) {
      for (const rules::PredicateInfo& p : rules->predicates()) names.push_back(p.name);
    }
    command_line_error(what, text, call->location,
                       "unknown predicate '" + internal::brief(call->name) + "'" +
                           rules::suggestion(call->name, names),
                       call->name.size(), err);
  }
  if (e.arity(*id) != static_cast<int>(call->args.size())) {
    command_line_error(what, text, call->location,
                       "'" + call->name + "' takes " + std::to_string(e.arity(*id)) +
                           " arguments, not " + std::to_string(call->args.size()),
                       call->name.size(), err);
  }
  for (const internal::Node& n : call->args) {
    const bool value =
        n.kind == internal::Node::Kind::kInt || n.kind == internal::Node::Kind::kFloat ||
        n.kind == internal::Node::Kind::kSymbol || n.kind == internal::Node::Kind::kString;
    const bool pattern =
        n.kind == internal::Node::Kind::kVariable || n.kind == internal::Node::Kind::kWildcard;
    if (value || (pattern && !values_only)) continue;
    command_line_error(
        what, text, n.location,
        "'" + internal::brief(internal::to_text(n)) + "' is not " +
            (values_only ? "a value: give a ground atom such as on(b3, b2)"
                         : "a value, a variable or _: a query is a pattern such as on(?x, b1)"),
        n.length, err);
  }
  return CommandAtom{call->name, call->args};
}

engine::Atom ground(const CommandAtom& a, engine::Engine& e) {
  engine::Atom out;
  out.predicate = *e.find_predicate(a.predicate);
  for (const internal::Node& n : a.args) {
    if (n.kind == internal::Node::Kind::kInt) {
      out.args.push_back(engine::Term::integer(n.int_value));
    } else if (n.kind == internal::Node::Kind::kFloat) {
      out.args.push_back(engine::Term::real(n.float_value));
    } else {
      out.args.push_back(e.symbol(n.name));
    }
  }
  return out;
}

// Does the atom match the query pattern (constants equal, a variable the same everywhere)?
// The pattern holds only values, variables and wildcards (parse_command_atom checked).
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
      case internal::Node::Kind::kInt:  // 1 matches 1 and 1.0, as == does in rules
        if (t.is_int() ? t.as_int() != n.int_value
                       : !t.is_float() || t.as_float() != static_cast<double>(n.int_value)) {
          return false;
        }
        break;
      case internal::Node::Kind::kFloat:
        if (!t.is_number() || t.to_double() != n.float_value) return false;
        break;
      default:  // a symbol
        if (!t.is_symbol() || e.symbols().name(t.as_symbol()) != n.name) return false;
        break;
    }
  }
  return true;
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

// False if `out` can no longer be written (a full disk, a closed pipe): reported on `err`.
bool written(std::ostream& out, std::ostream& err) {
  out.flush();
  if (out) return true;
  const int error = errno;
  err << "scenekb: error: cannot write the output"
      << (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) << "\n";
  return false;
}

// `eval --watch`: reloads the rules whenever a rule file changes and prints each reload's
// change set (`+ fact` / `- fact`, or JSON lines with "change": "+" or "-"), or its
// diagnostics, in which case the rules in effect stay.
int watch(const Options& o, Loaded& l, const std::optional<CommandAtom>& query, std::ostream& out,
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
    if (!written(out, err)) return 1;
  }
  return 0;
}

int eval(const Options& o, std::ostream& out, std::ostream& err) {
  std::unique_ptr<Loaded> l = load(o, err);
  if (!l) return 1;
  engine::Engine& e = l->engine;
  std::optional<CommandAtom> query;
  if (o.query) query = parse_command_atom(*o.query, e, l->live.current(), "query", false, err);
  std::vector<std::string> lines;
  for (engine::FactId f : e.facts()) {
    if (query && !matches_atom(e, e.atom(f), *query)) continue;
    lines.push_back(o.json ? rules::to_json_line(e, e.atom(f)) : e.format(e.atom(f)));
  }
  std::sort(lines.begin(), lines.end());
  for (const std::string& s : lines) out << s << "\n";
  if (!written(out, err)) return 1;
  if (o.watch) return watch(o, *l, query, out, err);
  return 0;
}

int explain_or_why_not(const Options& o, bool explain, std::ostream& out, std::ostream& err) {
  std::unique_ptr<Loaded> l = load(o, err);
  if (!l) return 1;
  engine::Engine& e = l->engine;
  const engine::Atom atom =
      ground(parse_command_atom(o.atom, e, l->live.current(), "atom", true, err), e);
  if (!explain) {
    out << e.why_not(atom).to_string();
    return written(out, err) ? 0 : 1;
  }
  auto f = e.find(atom);
  if (!f || !e.is_in(*f)) {
    out << e.format(atom) << " does not hold; 'scenekb why-not' says which condition fails\n";
    written(out, err);
    return 1;
  }
  out << e.explain(*f).to_string();
  return written(out, err) ? 0 : 1;
}

int graph(const Options& o, std::ostream& out, std::ostream& err) {
  std::unique_ptr<Loaded> l = load(o, err);
  if (!l) return 1;
  out << engine::to_dot(l->engine.dependency_graph());
  return written(out, err) ? 0 : 1;
}

// The command line's grammar. Options are typed, unknown ones and stray arguments are errors,
// and an option given twice where one is meant is an error rather than "the last wins".
struct Grammar {
  CLI::App app{"scenekb: check, evaluate and explain the rule files of a tabletop world model",
               "scenekb"};
  CLI::App* check = nullptr;
  CLI::App* eval = nullptr;
  CLI::App* explain = nullptr;
  CLI::App* why_not = nullptr;
  CLI::App* graph = nullptr;
  CLI::App* replay = nullptr;
  CLI::App* perceive = nullptr;
  CLI::App* help = nullptr;

  explicit Grammar(Options& o) {
    app.require_subcommand(1, 1);
    app.fallthrough(false);
    check = app.add_subcommand("check", "check rule files and report every problem");
    check->add_option("files", o.files, "rule files")->required()->type_name("FILE");
    input_limit(check, o);
    eval = app.add_subcommand("eval", "print the facts that hold");
    inputs(eval, o);
    eval->add_flag("--json", o.json, "one JSON object per fact, as facts files read them");
    eval->add_option("--query", o.query, "only facts matching a pattern such as 'on(?x, b1)'")
        ->type_name("PATTERN");
    eval->add_flag("--watch", o.watch, "reload the rules on every save, print what changed");
    explain = app.add_subcommand("explain", "why a fact holds");
    inputs(explain, o);
    explain->add_option("atom", o.atom, "a ground atom such as 'on(b2, b1)'")->required();
    explain->add_option("--depth", o.explain_depth, "how many derivation steps deep to show")
        ->capture_default_str()
        ->check(kPositiveCount);
    why_not = app.add_subcommand("why-not", "why an atom does not hold");
    inputs(why_not, o);
    why_not->add_option("atom", o.atom, "a ground atom such as 'on(b3, b1)'")->required();
    graph = app.add_subcommand("graph", "the dependency graph of facts and justifications");
    inputs(graph, o);
    graph->add_flag("--dot", o.dot, "as Graphviz DOT (the only format)")->required();
    replay = app.add_subcommand(
        "replay", "run an observation stream (JSON lines) through a world model, step by step");
    replay->add_option("--rules", o.replay.rules, "the world model's rule file")
        ->required()
        ->type_name("FILE")
        ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    replay->add_option("stream", o.replay.stream, "the observations, one JSON object a line")
        ->required()
        ->type_name("STREAM");
    replay->add_flag("--json", o.replay.json, "one JSON object per step");
    replay
        ->add_option("--max-input-bytes", o.replay.max_input_bytes,
                     "refuse a stream larger than this")
        ->capture_default_str()
        ->check(kPositiveCount);
    CLI::Option* replay_explain =
        replay->add_option("--explain", o.replay.explain, "explain this fact ...")
            ->type_name("FACT");
    CLI::Option* replay_at =
        replay->add_option("--at", o.replay.at, "... after this step (a line of the stream)")
            ->type_name("STEP")
            ->check(kPositiveCount);
    replay
        ->add_option("--history", o.replay.history,
                     "what updates did to this object (after --at STEP, or the last step)")
        ->type_name("ID");
    replay_explain->needs(replay_at);
    add_perceive(o.perceive);
    help = app.add_subcommand("help", "this text");
    app.footer(
        "--rules may be given several times: later files override parameters of earlier ones.\n"
        "FACTS is YAML (facts: [...], events: [...]) or JSON lines ({\"pred\": ..., \"args\": "
        "[...]}).\n'scenekb COMMAND --help' describes one command. Exit status: 0 done, 1 "
        "problems in the files, 2 a wrong command line.");
  }

  void add_perceive(PerceiveOptions& p) {
    perceive = app.add_subcommand(
        "perceive",
        "segment one frame (and recognise known objects in it) and print what was found "
        "and the relations it is in");
    CLI::Option* cloud =
        perceive->add_option("cloud", p.cloud, "a point cloud (PCD)")->type_name("FILE.pcd");
    CLI::Option* depth =
        perceive->add_option("--depth", p.depth, "a depth image (16-bit, see --depth-scale)")
            ->type_name("IMAGE");
    CLI::Option* color =
        perceive->add_option("--color", p.color, "its registered colour image")->type_name("IMAGE");
    depth->needs(color);
    color->needs(depth);
    cloud->excludes(depth);
    cloud->excludes(color);
    // The camera of an image pair. A PCD file says nothing of its camera but its size, and
    // a 640x480 cloud gets the Kinect's (pcd.h): these are refused with one rather than
    // silently ignored.
    CLI::Option* depth_scale =
        perceive->add_option("--depth-scale", p.depth_scale, "metres per depth unit")
            ->capture_default_str()
            ->check(kPositiveNumber);
    CLI::Option* fx = perceive->add_option("--fx", p.fx, "focal length in pixels (image pair)")
                          ->capture_default_str()
                          ->check(kPositiveNumber);
    CLI::Option* fy = perceive->add_option("--fy", p.fy, "focal length in pixels (image pair)")
                          ->capture_default_str()
                          ->check(kPositiveNumber);
    CLI::Option* cx =
        perceive->add_option("--cx", p.cx, "principal point (default: the image's centre)")
            ->check(kFiniteNumber);
    CLI::Option* cy = perceive->add_option("--cy", p.cy, "principal point")->check(kFiniteNumber);
    cx->needs(cy);
    cy->needs(cx);
    for (CLI::Option* camera : {depth_scale, fx, fy, cx, cy}) cloud->excludes(camera);
    perceive->add_option("--rules", p.rules, "the rule file (default: rules/tabletop.yaml)")
        ->type_name("FILE")
        ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    perceive->add_option("--clustering", p.clustering, "how touching objects are parted")
        ->capture_default_str()
        ->check(CLI::IsMember({"convex", "euclidean"}));
    perceive->add_flag("--json", p.json, "one JSON document");
    perceive->add_option("--annotate", p.annotate, "write the colour image with the segments")
        ->type_name("OUT.png")
        ->check(kNotEmpty);
    CLI::Option* models =
        perceive
            ->add_option("--models", p.models,
                         "recognise these objects (a model file: docs/perception.md)")
            ->type_name("FILE.yaml");
    perceive
        ->add_option("--templates", p.templates,
                     "LINE-MOD templates saved before, instead of training from the models")
        ->type_name("FILE.yml.gz")
        ->needs(models);
    perceive->add_option("--save-templates", p.save_templates, "save the templates used")
        ->type_name("FILE.yml.gz")
        ->needs(models);
    perceive->add_option("--threshold", p.threshold, "LINE-MOD's least similarity, 0..1")
        ->capture_default_str()
        ->check(kUnitInterval)
        ->needs(models);
    perceive->add_option("--source", p.source, "linemod_hs (shape and colour) or linemod (shape)")
        ->capture_default_str()
        ->check(CLI::IsMember({"linemod", "linemod_hs"}))
        ->needs(models);
  }

  static void input_limit(CLI::App* sub, Options& o) {
    sub->add_option("--max-input-bytes", o.max_input_bytes,
                    "refuse a rule or facts file larger than this")
        ->capture_default_str()
        ->check(kPositiveCount);
  }

  static void inputs(CLI::App* sub, Options& o) {
    sub->add_option("--rules", o.rules, "a rule file (several: later ones override parameters)")
        ->required()
        ->type_name("FILE");
    sub->add_option("--facts", o.facts, "the facts file: YAML or JSON lines")
        ->required()
        ->type_name("FACTS")
        ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    input_limit(sub, o);
    sub->add_option("--max-facts", o.max_facts, "stop with an error past this many facts")
        ->capture_default_str()
        ->check(kPositiveCount);
    sub->add_option("--max-justifications", o.max_justifications,
                    "stop with an error past this many derivations")
        ->capture_default_str()
        ->check(kPositiveCount);
  }
};

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        const WatchControl* watch) {
  watch_control_ = watch;
  Options o;
  Grammar g(o);
  const std::vector<std::string> commands{"check", "eval",   "explain",  "why-not",
                                          "graph", "replay", "perceive", "help"};
  if (!args.empty() && !args[0].starts_with("-") &&
      std::find(commands.begin(), commands.end(), args[0]) == commands.end()) {
    err << "scenekb: error: unknown command '" << internal::brief(args[0]) << "'"
        << rules::suggestion(args[0], commands) << "\n"
        << "Run 'scenekb --help' for the commands.\n";
    return 2;
  }
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
    g.app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    // `scenekb eval --help` describes eval; `scenekb --help` everything.
    const CLI::App* asked = &g.app;
    for (const CLI::App* sub : g.app.get_subcommands()) asked = sub;
    out << asked->help();
    return written(out, err) ? 0 : 1;
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    if (args.empty()) message = "no command given";
    // CLI11 says "--facts: At Most 1 required but received 2".
    if (auto at = message.find(": At Most 1 required but received"); at != std::string::npos) {
      message = message.substr(0, at) + " is given more than once; give it once";
    }
    err << "scenekb: error: " << message << "\n"
        << "Run 'scenekb --help' for the commands, 'scenekb COMMAND --help' for one.\n";
    return 2;
  }
  try {
    if (g.app.got_subcommand(g.help)) {
      out << g.app.help();
      return written(out, err) ? 0 : 1;
    }
    if (g.app.got_subcommand(g.check)) return check(o, out, err);
    if (g.app.got_subcommand(g.eval)) return eval(o, out, err);
    if (g.app.got_subcommand(g.explain)) return explain_or_why_not(o, true, out, err);
    if (g.app.got_subcommand(g.why_not)) return explain_or_why_not(o, false, out, err);
    if (g.app.got_subcommand(g.replay)) {
      o.replay.max_facts = o.max_facts;
      o.replay.max_justifications = o.max_justifications;
      const int status = replay(o.replay, out, err);
      return written(out, err) ? status : 1;
    }
    if (g.app.got_subcommand(g.perceive)) {
      if (o.perceive.cloud.empty() && o.perceive.depth.empty()) {
        err << "scenekb: error: perceive needs a cloud (FILE.pcd) or --depth and --color\n";
        return 2;
      }
      const int status = perceive(o.perceive, out, err);
      return written(out, err) ? status : 1;
    }
    return graph(o, out, err);
  } catch (const CommandLineError&) {
    return 2;
  } catch (const engine::EngineError& e) {
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    err << "scenekb: error: out of memory (see --max-facts and --max-justifications)\n";
    return 1;
  } catch (const std::exception& e) {  // a file system error while watching, say
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace scenekb::cli
