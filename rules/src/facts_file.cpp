// Facts files in YAML or JSON lines (both read with yaml-cpp: a JSON object is YAML too).
#include "scenekb/rules/facts_file.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <set>

#include "syntax.h"

namespace scenekb::rules {

namespace {

using engine::Constant;

SourceLocation where(const std::string& path, const YAML::Mark& m, int line_offset = 0) {
  if (m.line < 0) return {path, line_offset + 1, 0};
  return {path, m.line + 1 + line_offset, m.column + 1};
}

// A JSON/YAML scalar: quoted is a symbol; plain is an integer, a double, or a word.
Constant scalar_constant(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() != "!") {
    std::int64_t i = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
    if (ec == std::errc() && end == s.data() + s.size()) return {i};
    double d = 0;
    auto [dend, dec] = std::from_chars(s.data(), s.data() + s.size(), d);
    if (dec == std::errc() && dend == s.data() + s.size()) return {d};
  }
  return Constant::symbol(s);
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
          e.args.push_back(scalar_constant(a));
        }
      } else {
        d_.error(kat, "unknown key '" + key + "'" + suggestion(key, {"pred", "args", "event"}),
                 key.size());
        ok = false;
      }
    }
    if (!named) {
      d_.error(at, "missing \"pred\" (or \"event\")");
      ok = false;
    }
    if (ok) (event ? out.events : out.facts).push_back(std::move(e));
  }

  // `block(b1)` in a YAML list.
  void atom_text(const YAML::Node& n, std::vector<FactEntry>& out) {
    internal::Text t{n.Scalar(), where(path_, n.Mark()), true};
    std::vector<internal::SyntaxError> errors;
    auto call = internal::parse_pattern(t, errors);
    for (const auto& e : errors) d_.error(e.location, e.message, e.length);
    if (!call) return;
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
                       internal::to_text(a) + "'",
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
    std::size_t begin = 0;
    for (int line = 0; begin < text.size(); ++line) {
      std::size_t end = text.find('\n', begin);
      if (end == std::string::npos) end = text.size();
      const std::string row = text.substr(begin, end - begin);
      begin = end + 1;
      if (row.find_first_not_of(" \t\r") == std::string::npos) continue;
      try {
        reader.object(YAML::Load(row), line, out);
      } catch (const YAML::Exception& e) {
        diagnostics.error(where(path, e.mark, line), "JSON syntax: " + e.msg);
      }
    }
    return out;
  }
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

void check_facts(const FactsFile& facts, const RuleSet& rules, Diagnostics& diagnostics) {
  std::set<std::string> warned;
  auto check = [&](const FactEntry& e, bool event) {
    const PredicateInfo* p = rules.find_predicate(e.predicate);
    if (p == nullptr) {
      if (warned.insert(e.predicate).second) {
        diagnostics.warning(e.location, "'" + e.predicate + "' is not used by the rules",
                            e.predicate.size());
      }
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
  std::vector<engine::ChangeSet> out;
  engine::Batch batch;
  for (const FactEntry& e : facts.facts) {
    batch.assert_fact(to_atom(e, engine), {e.location.to_string(), std::nullopt});
  }
  out.push_back(engine.apply(batch));
  for (const FactEntry& e : facts.events) {
    out.push_back(engine.fire(to_atom(e, engine), {e.location.to_string(), std::nullopt}));
  }
  return out;
}

namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char* const kHex = "0123456789abcdef";
          out += "\\u00";
          out += kHex[(c >> 4) & 0xF];
          out += kHex[c & 0xF];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// Shortest text that reads back as the same double, with a '.' so it reads back as a double.
std::string json_double(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no infinities or NaN
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string to_json_line(const engine::Engine& engine, engine::AtomView atom) {
  std::string out =
      "{\"pred\": " + json_string(engine.predicate_name(atom.predicate)) + ", \"args\": [";
  for (std::size_t i = 0; i < atom.args.size(); ++i) {
    const engine::Term& t = atom.args[i];
    if (i > 0) out += ", ";
    if (t.is_symbol()) {
      out += json_string(engine.symbols().name(t.as_symbol()));
    } else if (t.is_int()) {
      out += std::to_string(t.as_int());
    } else {
      out += json_double(t.as_float());
    }
  }
  return out + "]}";
}

}  // namespace scenekb::rules
