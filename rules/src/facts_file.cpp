// Facts files in YAML (yaml-cpp) or JSON lines (json_facts.cpp, nlohmann/json). Both follow
// the rule language's value syntax (engine/syntax.h): a fact read back from `eval` output,
// text or JSON, is the fact that was written.
#include "scenekb/rules/facts_file.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "json_facts.h"
#include "read_file.h"
#include "scenekb/engine/syntax.h"
#include "scenekb/rules/yaml_text.h"
#include "syntax.h"

namespace scenekb::rules {

namespace {

using engine::Constant;

SourceLocation where(const std::string& path, const YAML::Mark& m, int line_offset = 0) {
  if (m.line < 0) return {path, line_offset + 1, 0};
  return {path, m.line + 1 + line_offset, m.column + 1};
}

// A YAML scalar: quoted is a symbol. Plain is a number if it is written as the rule language
// writes numbers (an optional '-', digits, a fraction, an exponent), and then it must be a
// finite double or a 64-bit integer; any other plain word is a symbol (`nan`, `inf` and
// `0x10` too: the language has no such numbers, and writes such symbols quoted).
std::optional<Constant> scalar_constant(const YAML::Node& n, std::string& error) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return Constant::symbol(s);
  const bool negative = !s.empty() && s[0] == '-';
  const std::string_view digits = std::string_view{s}.substr(negative ? 1 : 0);
  const bool numeric =
      !digits.empty() &&
      ((digits[0] >= '0' && digits[0] <= '9') ||
       (digits[0] == '.' && digits.size() > 1 && digits[1] >= '0' && digits[1] <= '9'));
  if (!numeric) return Constant::symbol(s);
  const engine::NumberText number = engine::scan_number(digits);
  if (!number.error.empty() || number.length != digits.size()) {
    error = number.error.empty() ? "malformed number '" + internal::brief(s) + "'" : number.error;
    return std::nullopt;
  }
  if (number.is_float) return Constant(negative ? -number.value : number.value);
  auto v = engine::signed_integer(number.magnitude, negative);
  if (!v) {
    error = "integer out of range (integers have 64 bits)";
    return std::nullopt;
  }
  return Constant(*v);
}

class FactsReader {
 public:
  FactsReader(const std::string& path, Diagnostics& d) : path_(path), d_(d) {}

  // `{"pred": ..., "args": [...]}` or `{"event": ..., "args": [...]}`.
  void object(const YAML::Node& n, int line_offset, FactsFile& out) {
    const SourceLocation at = where(path_, n.Mark(), line_offset);
    if (!n.IsMap()) {
      d_.error(at, "expected an object {\"pred\": name, \"args\": [...]}");
      return;
    }
    FactEntry e;
    e.location = at;
    bool event = false;
    bool named = false;
    bool ok = true;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      const YAML::Node v = it->second;  // a copy: it-> yields a temporary
      const SourceLocation kat = where(path_, it->first.Mark(), line_offset);
      if (key == "pred" || key == "event") {
        if (!v.IsScalar() || v.Scalar().empty()) {
          d_.error(kat, "'" + key + "' is a predicate name");
          ok = false;
          continue;
        }
        if (std::string problem = engine::predicate_name_problem(v.Scalar()); !problem.empty()) {
          d_.error(where(path_, v.Mark(), line_offset), problem, v.Scalar().size());
          named = true;  // named, badly: no second error for a missing name
          ok = false;
          continue;
        }
        e.predicate = v.Scalar();
        event = key == "event";
        named = true;
      } else if (key == "args") {
        if (!v.IsSequence()) {
          d_.error(kat, "'args' is a list of values");
          ok = false;
          continue;
        }
        for (const YAML::Node& a : v) {
          if (!a.IsScalar()) {
            d_.error(where(path_, a.Mark(), line_offset), "an argument is a string or a number");
            ok = false;
            continue;
          }
          std::string error;
          if (auto c = scalar_constant(a, error)) {
            e.args.push_back(std::move(*c));
          } else {
            d_.error(where(path_, a.Mark(), line_offset), error, a.Scalar().size());
            ok = false;
          }
        }
      } else if (key == "t") {
        std::string error;
        auto c = v.IsScalar() ? scalar_constant(v, error) : std::nullopt;
        if (!c || c->is_symbol()) {
          d_.error(where(path_, v.Mark(), line_offset), "'t' is the event's time, a number");
          ok = false;
          continue;
        }
        e.time = c->is_int() ? static_cast<double>(c->int_value()) : c->float_value();
      } else {
        d_.error(kat, "unknown key '" + key + "'" + suggestion(key, {"pred", "args", "event", "t"}),
                 key.size());
        ok = false;
      }
    }
    if (!named) {
      d_.error(at, "missing \"pred\" (or \"event\")");
      ok = false;
    }
    if (named && !event && e.time) {
      d_.error(at, "only an event has a time ('t'): a fact holds until it is retracted");
      ok = false;
    }
    if (ok) (event ? out.events : out.facts).push_back(std::move(e));
  }

  // `block(b1)` in a YAML list; `reset` alone is a fact without arguments, as the engine
  // writes it.
  void atom_text(const YAML::Node& n, std::vector<FactEntry>& out) {
    internal::Text t{n.Scalar(), where(path_, n.Mark()), true, {}};
    if (const std::string& word = n.Scalar();
        engine::is_identifier(word) && !engine::is_keyword(word)) {
      if (std::string problem = engine::predicate_name_problem(word); !problem.empty()) {
        d_.error(t.location, problem, word.size());
        return;
      }
      out.push_back({word, {}, t.location, std::nullopt});
      return;
    }
    std::vector<internal::SyntaxError> errors;
    auto call = internal::parse_pattern(t, errors);
    for (const auto& e : errors) d_.error(e.location, e.message, e.length);
    if (!call) return;
    if (std::string problem = engine::predicate_name_problem(call->name); !problem.empty()) {
      d_.error(call->location, problem, call->name.size());
      return;
    }
    FactEntry e;
    e.predicate = call->name;
    e.location = call->location;
    for (const internal::Node& a : call->args) {
      switch (a.kind) {
        case internal::Node::Kind::kInt:
          e.args.emplace_back(a.int_value);
          break;
        case internal::Node::Kind::kFloat:
          e.args.emplace_back(a.float_value);
          break;
        case internal::Node::Kind::kSymbol:
        case internal::Node::Kind::kString:
          e.args.push_back(Constant::symbol(a.name));
          break;
        default:
          d_.error(a.location,
                   "a fact's argument is a value (a word or a number), not '" +
                       internal::brief(internal::to_text(a)) + "'",
                   a.length);
          return;
      }
    }
    out.push_back(std::move(e));
  }

  void yaml_list(const YAML::Node& list, bool events, FactsFile& out) {
    if (list.IsNull()) return;
    if (!list.IsSequence()) {
      d_.error(where(path_, list.Mark()), "expected a list of facts, e.g. - block(b1)");
      return;
    }
    for (const YAML::Node& item : list) {
      if (item.IsScalar()) {
        atom_text(item, events ? out.events : out.facts);
      } else if (item.IsMap()) {
        FactsFile one;
        object(item, 0, one);
        for (FactEntry& e : one.facts) (events ? out.events : out.facts).push_back(std::move(e));
        for (FactEntry& e : one.events) out.events.push_back(std::move(e));
      } else {
        d_.error(where(path_, item.Mark()),
                 "a fact is written block(b1) or {pred: block, args: [b1]}");
      }
    }
  }

 private:
  const std::string& path_;
  Diagnostics& d_;
};

}  // namespace

FactsFile parse_facts(const std::string& path, const std::string& text, Diagnostics& diagnostics) {
  FactsFile out;
  FactsReader reader(path, diagnostics);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    out.facts.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1);
    std::size_t begin = 0;
    for (int line = 1; begin < text.size(); ++line) {
      std::size_t end = text.find('\n', begin);
      if (end == std::string::npos) end = text.size();
      const std::string_view row(text.data() + begin, end - begin);
      begin = end + 1;
      if (row.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      internal::read_json_fact(path, line, row, out, diagnostics);
    }
    return out;
  }
  if (!check_yaml_text(path, text, diagnostics)) return out;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    diagnostics.error(where(path, e.mark), "YAML syntax: " + e.msg);
    return out;
  }
  if (root.IsNull()) return out;
  if (root.IsSequence()) {
    reader.yaml_list(root, false, out);
    return out;
  }
  if (!root.IsMap()) {
    diagnostics.error(where(path, root.Mark()), "a facts file has 'facts:' (and 'events:') lists");
    return out;
  }
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "facts" || key == "events") {
      reader.yaml_list(it->second, key == "events", out);
    } else {
      diagnostics.error(where(path, it->first.Mark()),
                        "unknown section '" + key + "'" + suggestion(key, {"facts", "events"}) +
                            ": a facts file has 'facts:' and 'events:'",
                        key.size());
    }
  }
  return out;
}

std::optional<FactsFile> read_facts_file(const std::string& path, std::size_t max_bytes,
                                         const RuleSet* rules, Diagnostics& diagnostics,
                                         SourceTexts& sources) {
  internal::FileText text = internal::read_file(path, max_bytes);
  if (!text.text) {
    diagnostics.error({path, 0, 0}, "cannot read facts file '" + path + "': " + text.error);
    return std::nullopt;
  }
  Diagnostics found;
  FactsFile facts = parse_facts(path, *text.text, found);
  if (rules != nullptr) check_facts(facts, *rules, found);
  if (!found.empty()) sources.add(path, std::move(*text.text));
  diagnostics.append(found);
  return facts;
}

void check_facts(const FactsFile& facts, const RuleSet& rules, Diagnostics& diagnostics) {
  // Predicates the rules do not know: the first use fixes the arity (and whether it is an
  // event), as the engine will.
  std::map<std::string, std::pair<const FactEntry*, bool>> unknown;
  auto check = [&](const FactEntry& e, bool event) {
    const PredicateInfo* p = rules.find_predicate(e.predicate);
    if (p == nullptr) {
      auto [it, first] = unknown.emplace(e.predicate, std::make_pair(&e, event));
      if (first) {
        diagnostics.warning(e.location, "'" + e.predicate + "' is not used by the rules",
                            e.predicate.size());
      } else if (it->second.first->args.size() != e.args.size()) {
        diagnostics.error(e.location,
                          "'" + e.predicate + "' has " + std::to_string(e.args.size()) +
                              " arguments here but " +
                              std::to_string(it->second.first->args.size()) + " before",
                          e.predicate.size());
        diagnostics.note("first used at " + it->second.first->location.to_string());
      }
      return;
    }
    if (p->role == PredicateInfo::Role::kDerived) {
      diagnostics.error(e.location,
                        "'" + e.predicate +
                            "' is derived by the rules: a facts file gives premises, the rules "
                            "derive the rest",
                        e.predicate.size());
      diagnostics.note("derived by the rule whose 'then:' is at " + p->location.to_string());
      return;
    }
    if (event != (p->role == PredicateInfo::Role::kEvent)) {
      diagnostics.error(e.location,
                        "'" + e.predicate + "' is " +
                            (event ? "not an event" : "an event: list it under 'events:'"),
                        e.predicate.size());
      return;
    }
    if (static_cast<int>(e.args.size()) != p->arity) {
      diagnostics.error(e.location,
                        "'" + e.predicate + "' takes " + std::to_string(p->arity) +
                            " arguments, not " + std::to_string(e.args.size()),
                        e.predicate.size());
      return;
    }
    for (std::size_t i = 0; i < p->types.size() && i < e.args.size(); ++i) {
      const PredicateInfo::Type t = p->types[i];
      const bool symbol = e.args[i].is_symbol();
      if ((t == PredicateInfo::Type::kNumber && symbol) ||
          (t == PredicateInfo::Type::kSymbol && !symbol)) {
        diagnostics.error(e.location,
                          "type error: argument " + std::to_string(i + 1) + " of '" + e.predicate +
                              "' is " + (symbol ? "a symbol" : "a number") +
                              ", but it is declared " + (symbol ? "number" : "symbol"),
                          e.predicate.size());
      }
    }
  };
  for (const FactEntry& e : facts.facts) check(e, false);
  for (const FactEntry& e : facts.events) check(e, true);
}

namespace {

engine::Atom to_atom(const FactEntry& e, engine::Engine& engine) {
  engine::Atom a;
  a.predicate = engine.predicate(e.predicate, static_cast<int>(e.args.size()));
  for (const Constant& c : e.args) {
    if (c.is_symbol()) {
      a.args.push_back(engine.symbol(c.symbol_name()));
    } else if (c.is_int()) {
      a.args.push_back(engine::Term::integer(c.int_value()));
    } else {
      a.args.push_back(engine::Term::real(c.float_value()));
    }
  }
  return a;
}

}  // namespace

std::vector<engine::ChangeSet> apply_facts(const FactsFile& facts, engine::Engine& engine) {
  FactsFile copy = facts;
  return apply_facts(std::move(copy), engine);
}

std::vector<engine::ChangeSet> apply_facts(FactsFile&& facts, engine::Engine& engine) {
  std::vector<engine::ChangeSet> out;
  engine::Batch batch;
  batch.reserve(facts.facts.size());
  for (FactEntry& e : facts.facts) {
    batch.assert_fact(to_atom(e, engine), {e.location.to_string(), std::nullopt});
    e = FactEntry{};
  }
  facts.facts = {};
  out.push_back(engine.apply(batch));
  batch = engine::Batch{};
  for (const FactEntry& e : facts.events) {
    try {
      out.push_back(engine.fire(to_atom(e, engine), {e.location.to_string(), e.time}));
    } catch (const engine::ResourceLimitError&) {
      throw;
    } catch (const engine::EngineError& error) {
      // An event the engine refuses (time going backwards, say) is the line's fault.
      if (error.location().known()) throw;
      throw engine::EngineError(error.detail(), e.location);
    }
  }
  return out;
}

}  // namespace scenekb::rules
