// Reading a rule file's YAML into a Document (yaml-cpp), with a location for every entry.
#include "document.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <set>

#include "scenekb/engine/syntax.h"
#include "scenekb/rules/yaml_text.h"

namespace scenekb::rules::internal {

namespace {

const std::vector<std::string> kTopKeys = {"version", "include",    "predicates", "events",
                                           "types",   "params",     "rules",      "updates",
                                           "export",  "conditions", "actions"};
const std::vector<std::string> kRuleKeys = {"when",    "then",    "rule",
                                            "replace", "disable", "description"};
const std::vector<std::string> kUpdateKeys = {"on",      "when",    "do",         "else",
                                              "replace", "disable", "description"};
const std::vector<std::string> kAlternativeKeys = {"when", "do", "description"};
const std::vector<std::string> kDeclKeys = {"args", "key"};

class Reader {
 public:
  Reader(const std::string& path, const std::string& text, Diagnostics& d)
      : path_(path), text_(text), d_(d) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text_.size(); ++i) {
      if (text_[i] == '\n') line_starts_.push_back(i + 1);
    }
  }

  Document read() {
    Document doc;
    doc.path = path_;
    if (!check_yaml_text(path_, text_, d_)) return doc;
    YAML::Node root;
    try {
      root = YAML::Load(text_);
    } catch (const YAML::ParserException& e) {
      d_.error(where(e.mark), "YAML syntax: " + e.msg);
      const std::string_view line = source_line(e.mark.line);
      if (line.find('[') != std::string_view::npos || line.find('{') != std::string_view::npos) {
        d_.note(
            "inside [...] or {...} YAML reads ',' and '?' itself: write conditions one per "
            "line, each starting with '- '");
      }
      return doc;
    }
    if (root.IsNull()) {
      d_.error({path_, 1, 1}, "the file is empty: a rule file starts with 'version: 1'");
      return doc;
    }
    if (!root.IsMap()) {
      d_.error(where(root.Mark()),
               "a rule file is a mapping of sections (version, params, rules, ...)");
      return doc;
    }
    bool has_version = false;
    for_each_entry(root, "section", kTopKeys,
                   [&](const std::string& key, const YAML::Node& k, const YAML::Node& v) {
                     if (key == "version") {
                       has_version = true;
                       version(v, doc);
                     } else if (key == "include") {
                       includes(v, doc);
                     } else if (key == "predicates" || key == "events") {
                       declarations(v, key == "events", doc);
                     } else if (key == "types") {
                       types(v, doc);
                     } else if (key == "conditions" || key == "actions") {
                       groups(v, key,
                              key == "conditions" ? doc.condition_groups : doc.action_groups);
                     } else if (key == "params") {
                       params(v, doc);
                     } else if (key == "rules") {
                       rules(v, doc);
                     } else if (key == "updates") {
                       updates(v, doc);
                     } else if (key == "export") {
                       exports(v, doc);
                     }
                     (void)k;
                   });
    if (!has_version) {
      d_.error(where(root.Mark()), "missing 'version: 1' at the top of the rule file");
    }
    return doc;
  }

 private:
  SourceLocation where(const YAML::Mark& m) const {
    if (m.line < 0) return {path_, 0, 0};
    return {path_, m.line + 1, m.column + 1};
  }

  // Line `line0` (0-based), found through the line index: every scalar asks for its line,
  // and a scan from the top each time made big files quadratic.
  std::string_view source_line(int line0) const {
    if (line0 < 0 || static_cast<std::size_t>(line0) >= line_starts_.size()) return {};
    const std::size_t begin = line_starts_[static_cast<std::size_t>(line0)];
    std::size_t end = text_.find('\n', begin);
    if (end == std::string::npos) end = text_.size();
    return std::string_view{text_}.substr(begin, end - begin);
  }

  // The scalar with the position of each of its characters. A scalar on one line is found
  // verbatim after its mark. One over several lines (folded: its line breaks and indentation
  // are spaces) is matched character by character from its mark, each line a segment; if a
  // character does not match (an escape sequence), positions fall back to its start.
  Text text_of(const YAML::Node& n) const {
    Text t;
    t.text = n.Scalar();
    const YAML::Mark m = n.Mark();
    t.location = where(m);
    const std::string_view line = source_line(m.line);
    const auto col = static_cast<std::size_t>(std::max(m.column, 0));
    const bool quoted = col < line.size() && (line[col] == '"' || line[col] == '\'');
    const std::size_t start = quoted ? col + 1 : col;
    if (quoted) t.location.column += 1;
    if (start <= line.size() && line.compare(start, t.text.size(), t.text) == 0) return t;
    t.exact = align(t, m, quoted);
    return t;
  }

  // Matches the scalar's characters to the source from its mark: whitespace in the value
  // stands for any run of whitespace and line breaks there (folding), and a block scalar's
  // indicator line (`>-`, `|`) is skipped.
  bool align(Text& t, const YAML::Mark& m, bool quoted) const {
    if (m.line < 0 || static_cast<std::size_t>(m.line) >= line_starts_.size()) return false;
    std::size_t p = line_starts_[static_cast<std::size_t>(m.line)] +
                    static_cast<std::size_t>(std::max(m.column, 0)) + (quoted ? 1 : 0);
    if (p < text_.size() && (text_[p] == '>' || text_[p] == '|')) {
      p = text_.find('\n', p);
      if (p == std::string::npos) return false;
    }
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    int last_line = -1;
    for (std::size_t i = 0; i < t.text.size(); ++i) {
      const char c = t.text[i];
      if (space(c)) continue;
      while (p < text_.size() && space(text_[p])) ++p;
      if (p >= text_.size() || text_[p] != c) return false;
      const auto next_line = std::upper_bound(line_starts_.begin(), line_starts_.end(), p);
      const auto line0 = static_cast<int>(next_line - line_starts_.begin()) - 1;
      const std::size_t column0 = p - line_starts_[static_cast<std::size_t>(line0)];
      if (line0 != last_line) {
        t.segments.push_back({i, line0 + 1, static_cast<int>(column0) + 1});
        last_line = line0;
      } else {
        // Within a line the columns follow the offsets, unless spaces were squeezed.
        const Text::Segment& s = t.segments.back();
        if (static_cast<std::size_t>(s.column) + (i - s.offset) != column0 + 1) {
          t.segments.push_back({i, line0 + 1, static_cast<int>(column0) + 1});
        }
      }
      ++p;
    }
    if (t.segments.empty()) return false;
    t.location = {path_, t.segments.front().line, t.segments.front().column};
    return true;
  }

  bool is_plain(const YAML::Node& n) const { return n.Tag() == "?"; }

  template <class F>
  void for_each_entry(const YAML::Node& map, const char* what, const std::vector<std::string>& keys,
                      F f) {
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node k = it->first;  // a copy: it-> yields a temporary
      if (!k.IsScalar()) {
        d_.error(where(k.Mark()), std::string("a ") + what + " name must be a plain word");
        continue;
      }
      const std::string& key = k.Scalar();
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        d_.error(where(k.Mark()),
                 "unknown " + std::string(what) + " '" + key + "'" + suggestion(key, keys),
                 key.size());
        std::string list;
        for (const std::string& s : keys) list += (list.empty() ? "" : ", ") + s;
        d_.note("expected one of: " + list);
        continue;
      }
      if (!seen.insert(key).second) {
        d_.error(where(k.Mark()), "'" + key + "' appears twice here", key.size());
        continue;
      }
      f(key, k, it->second);
    }
  }

  void version(const YAML::Node& v, Document& doc) {
    if (v.IsScalar() && is_plain(v)) {
      try {
        doc.version = v.as<int>();
      } catch (const YAML::Exception&) {
        doc.version = -1;
      }
    } else {
      doc.version = -1;
    }
    if (doc.version != 1) {
      d_.error(where(v.Mark()), "unsupported version: this scenekb reads rule files of version 1");
      doc.version = 1;
    }
  }

  // `export: [on, onTable, near]`: the predicates a world model reports as relations.
  void exports(const YAML::Node& v, Document& doc) {
    auto one = [&](const YAML::Node& n) {
      if (!n.IsScalar()) {
        d_.error(where(n.Mark()), "an export is the name of a predicate");
        return;
      }
      doc.exports.push_back(text_of(n));
    };
    if (v.IsSequence()) {
      for (const YAML::Node& n : v) one(n);
    } else if (!v.IsNull()) {
      one(v);
    }
  }

  void includes(const YAML::Node& v, Document& doc) {
    auto one = [&](const YAML::Node& n) {
      if (!n.IsScalar()) {
        d_.error(where(n.Mark()), "an include is a file name");
        return;
      }
      doc.includes.push_back(text_of(n));
    };
    if (v.IsSequence()) {
      for (const YAML::Node& n : v) one(n);
    } else {
      one(v);
    }
  }

  // One argument or field: a type alone (`number`), or a name and its type (`x: number`,
  // which YAML reads inside [...] as a mapping of one entry). The type is checked once every
  // file's types are known.
  std::optional<FieldDecl> field(const YAML::Node& n, bool named) {
    FieldDecl f;
    const YAML::Node* type = &n;
    std::optional<YAML::Node> value;
    if (n.IsMap() && n.size() == 1) {
      const auto entry = n.begin();
      f.name = entry->first.Scalar();
      f.location = where(entry->first.Mark());
      value.emplace(entry->second);
      type = &*value;
      if (!engine::is_identifier(f.name)) {
        d_.error(f.location,
                 "a field's name is a word of letters, digits and '_', not '" + brief(f.name) + "'",
                 f.name.size());
        return std::nullopt;
      }
    } else {
      f.location = where(n.Mark());
    }
    if (!type->IsScalar() || type->Scalar().empty()) {
      d_.error(where(type->Mark()), named ? "a field is a name and its type, e.g. x: number"
                                          : "an argument is a type (number, symbol, any or a "
                                            "record type), or a name and its type, e.g. x: number");
      return std::nullopt;
    }
    f.type = type->Scalar();
    f.type_location = where(type->Mark());
    if (named && f.name.empty()) {
      d_.error(f.location, "a record's fields are named, e.g. [x: number, y: number]",
               f.type.size());
      return std::nullopt;
    }
    return f;
  }

  // The fields of a list, each name once.
  std::vector<FieldDecl> fields(const YAML::Node& list, bool named) {
    std::vector<FieldDecl> out;
    std::set<std::string> names;
    for (const YAML::Node& a : list) {
      auto f = field(a, named);
      if (!f) continue;
      if (!f->name.empty() && !names.insert(f->name).second) {
        d_.error(f->location, "field '" + f->name + "' is named twice", f->name.size());
        continue;
      }
      out.push_back(std::move(*f));
    }
    return out;
  }

  // `types:`: records (`point: [x: number, y: number, z: number]`) and views
  // (`box: {of: [pose, extents]}`).
  void types(const YAML::Node& v, Document& doc) {
    if (v.IsNull()) return;
    if (!v.IsMap()) {
      d_.error(where(v.Mark()),
               "'types' maps each name to its fields, e.g. point: [x: number, y: number, z: "
               "number], or to the attributes it joins, e.g. box: {of: [pose, extents]}");
      return;
    }
    std::set<std::string> seen;
    for (auto it = v.begin(); it != v.end(); ++it) {
      TypeDecl t;
      t.name = it->first.Scalar();
      t.location = where(it->first.Mark());
      if (!seen.insert(t.name).second) {
        d_.error(t.location, "type '" + t.name + "' is declared twice in this file", t.name.size());
        continue;
      }
      const YAML::Node body = it->second;  // a copy: it-> yields a temporary
      if (body.IsSequence()) {
        t.fields = fields(body, true);
        if (t.fields.empty()) {
          d_.error(t.location, "a record type has at least one field", t.name.size());
          continue;
        }
      } else if (body.IsMap() && body.size() == 1 && body.begin()->first.Scalar() == "of") {
        const YAML::Node of = body.begin()->second;
        if (of.IsSequence() && of.size() > 0) {
          for (const YAML::Node& n : of) {
            if (n.IsScalar()) {
              t.of.push_back(text_of(n));
            } else {
              d_.error(where(n.Mark()),
                       "a view lists attributes by name, e.g. of: [pose, extents]");
            }
          }
        } else {
          d_.error(where(of.Mark()), "a view lists attributes by name, e.g. of: [pose, extents]");
          continue;
        }
      } else {
        d_.error(where(body.Mark()),
                 "a type is a list of named fields, e.g. [x: number, y: number], or a view, "
                 "e.g. {of: [pose, extents]}");
        continue;
      }
      doc.types.push_back(std::move(t));
    }
  }

  void declarations(const YAML::Node& v, bool events, Document& doc) {
    const char* what = events ? "event" : "predicate";
    if (v.IsNull()) return;
    if (!v.IsMap()) {
      d_.error(where(v.Mark()), std::string("'") + (events ? "events" : "predicates") +
                                    "' maps each name to its argument types, e.g. pose: [symbol, "
                                    "number, number, number]");
      return;
    }
    std::set<std::string> seen;
    for (auto it = v.begin(); it != v.end(); ++it) {
      PredicateDecl decl;
      decl.name = it->first.Scalar();
      decl.location = where(it->first.Mark());
      decl.event = events;
      if (!seen.insert(decl.name).second) {
        d_.error(decl.location,
                 std::string(what) + " '" + decl.name + "' is declared twice in this file",
                 decl.name.size());
        continue;
      }
      const YAML::Node body = it->second;  // a copy: it-> yields a temporary
      // yaml-cpp's Node::operator= writes through to the node referred to, so the argument
      // list is tracked by pointer.
      const YAML::Node* args = &body;
      std::optional<YAML::Node> listed;
      if (body.IsMap()) {
        args = nullptr;
        for_each_entry(body, "declaration key", kDeclKeys,
                       [&](const std::string& key, const YAML::Node&, const YAML::Node& value) {
                         if (key == "args") {
                           listed.emplace(value);
                           args = &*listed;
                         } else if (events) {
                           d_.error(where(value.Mark()), "events have no key: they are not stored");
                         } else {
                           key_of(value, decl);
                         }
                       });
      }
      if (args != nullptr && args->IsSequence()) {
        decl.fields = fields(*args, false);
      } else if (args == nullptr || !args->IsNull() || !body.IsMap()) {
        d_.error(where(body.Mark()), std::string("a ") + what +
                                         " is declared with the list of its argument types, e.g. "
                                         "[symbol, number]");
        continue;
      }
      if (decl.key >= 0 && decl.key >= static_cast<int>(decl.fields.size())) {
        d_.error(decl.location,
                 "key " + std::to_string(decl.key) + " leaves no value argument: '" + decl.name +
                     "' has " + std::to_string(decl.fields.size()) + " arguments",
                 decl.name.size());
        decl.key = -1;
      }
      doc.predicates.push_back(std::move(decl));
    }
  }

  void key_of(const YAML::Node& value, PredicateDecl& decl) {
    int k = -1;
    if (value.IsScalar() && is_plain(value)) {
      try {
        k = value.as<int>();
      } catch (const YAML::Exception&) {
        k = -1;
      }
    }
    if (k < 0) {
      d_.error(where(value.Mark()),
               "'key' is how many leading arguments identify a fact, e.g. key: 1 for "
               "pose(object, x, y, z)");
      return;
    }
    decl.key = k;
  }

  void params(const YAML::Node& v, Document& doc) {
    if (v.IsNull()) return;
    if (!v.IsMap()) {
      d_.error(where(v.Mark()),
               "'params' maps each name to a number or a word, e.g. on_tolerance: 0.01");
      return;
    }
    std::set<std::string> seen;
    for (auto it = v.begin(); it != v.end(); ++it) {
      ParamDef p;
      p.name = it->first.Scalar();
      p.location = where(it->first.Mark());
      if (!seen.insert(p.name).second) {
        d_.error(p.location, "parameter '" + p.name + "' is defined twice in this file",
                 p.name.size());
        continue;
      }
      const YAML::Node value = it->second;  // a copy: it-> yields a temporary
      if (!value.IsScalar()) {
        d_.error(where(value.Mark()), "a parameter's value is a number or a word");
        continue;
      }
      if (!param_value(value, p.value)) continue;
      doc.params.push_back(std::move(p));
    }
  }

  bool param_value(const YAML::Node& value, ParamValue& out) {
    const std::string& s = value.Scalar();
    if (is_plain(value) && !s.empty()) {
      std::vector<SyntaxError> errors;
      Text t = text_of(value);
      if (auto n = parse_expression(t, errors)) {
        if (n->kind == Node::Kind::kInt) {
          out.kind = ParamValue::Kind::kInt;
          out.int_value = n->int_value;
          out.float_value = static_cast<double>(n->int_value);
          return true;
        }
        if (n->kind == Node::Kind::kFloat) {
          out.kind = ParamValue::Kind::kFloat;
          out.float_value = n->float_value;
          return true;
        }
        if (n->kind == Node::Kind::kSymbol) {
          out.kind = ParamValue::Kind::kSymbol;
          out.symbol = n->name;
          return true;
        }
      }
      d_.error(where(value.Mark()), "a parameter's value is a number or a word, not '" + s + "'",
               s.size());
      return false;
    }
    out.kind = ParamValue::Kind::kSymbol;
    out.symbol = s;
    return true;
  }

  // `when:` is a list of items, or one line of them separated by commas (comma_items).
  std::vector<Text> items(const YAML::Node& v, const char* what) {
    std::vector<Text> out;
    auto one = [&](const YAML::Node& n) {
      if (n.IsScalar()) {
        for (Text& item : comma_items(text_of(n), d_)) out.push_back(std::move(item));
      } else {
        d_.error(where(n.Mark()), std::string("each ") + what +
                                      " item is one line of text, e.g. - on(?a, ?b); a mapping or "
                                      "list here usually means a ':' or '-' too many");
      }
    };
    if (v.IsSequence()) {
      for (const YAML::Node& n : v) one(n);
    } else if (!v.IsNull()) {
      one(v);
    }
    return out;
  }

  std::optional<Text> single(const YAML::Node& v, const char* key, const char* example) {
    if (v.IsScalar()) return text_of(v);
    d_.error(where(v.Mark()),
             std::string("'") + key + "' takes one item, e.g. " + key + ": " + example);
    return std::nullopt;
  }

  bool flag(const YAML::Node& v, const char* key) {
    if (v.IsScalar() && is_plain(v)) {
      const std::string& s = v.Scalar();
      if (s == "true" || s == "yes") return true;
      if (s == "false" || s == "no") return false;
    }
    d_.error(where(v.Mark()), std::string("'") + key + "' is true or false");
    return false;
  }

  // `conditions:` / `actions:`: `name(?a, ?b):` and its items.
  void groups(const YAML::Node& v, const std::string& section, std::vector<GroupDef>& out) {
    if (v.IsNull()) return;
    const char* example = section == "conditions" ? "unseen(?o): [list of conditions]"
                                                  : "forget_object(?o): [list of actions]";
    if (!v.IsMap()) {
      d_.error(where(v.Mark()), "'" + section + "' maps each group to its items, e.g. " + example);
      return;
    }
    std::set<std::string> seen;
    for (auto it = v.begin(); it != v.end(); ++it) {
      const Text key = text_of(it->first);
      GroupDef g;
      g.location = key.location;
      std::vector<SyntaxError> errors;
      auto head = parse_pattern(key, errors);
      for (const SyntaxError& e : errors) d_.error(e.location, e.message, e.length);
      if (!head) continue;
      g.name = head->name;
      bool ok = true;
      for (const Node& a : head->args) {
        if (a.kind != Node::Kind::kVariable || !a.label.empty() ||
            std::find(g.parameters.begin(), g.parameters.end(), a.name) != g.parameters.end()) {
          d_.error(a.location,
                   "a group's parameters are ?variables, each once, e.g. " +
                       std::string(example).substr(0, std::string(example).find(':')),
                   a.length);
          ok = false;
          continue;
        }
        g.parameters.push_back(a.name);
      }
      if (!seen.insert(g.name).second) {
        d_.error(g.location, "group '" + g.name + "' is defined twice in this file", g.name.size());
        ok = false;
      }
      g.items = items(it->second, section == "conditions" ? "condition" : "action");
      if (g.items.empty()) {
        d_.error(g.location, "group '" + g.name + "' has no items", g.name.size());
        ok = false;
      }
      if (ok) out.push_back(std::move(g));
    }
  }

  template <class Def>
  bool named_section(const YAML::Node& v, const char* section, std::vector<Def>& out,
                     const std::function<void(Def&, const YAML::Node&)>& body) {
    if (v.IsNull()) return true;
    if (!v.IsMap()) {
      d_.error(where(v.Mark()), std::string("'") + section + "' maps each name to its definition");
      return false;
    }
    for (auto it = v.begin(); it != v.end(); ++it) {
      Def def;
      def.name = it->first.Scalar();
      def.location = where(it->first.Mark());
      if (!it->second.IsMap() && !(section[0] == 'r' && it->second.IsScalar())) {
        d_.error(where(it->second.Mark()),
                 std::string("the ") + (section[0] == 'r' ? "rule" : "update") + " '" + def.name +
                     "' needs its keys (" + (section[0] == 'r' ? "when, then" : "on, when, do") +
                     ") indented below its name" +
                     (section[0] == 'r' ? ", or the rule on one line: HEAD if CONDITIONS" : ""));
        continue;
      }
      body(def, it->second);
      out.push_back(std::move(def));
    }
    return true;
  }

  void rules(const YAML::Node& v, Document& doc) {
    named_section<RuleDef>(v, "rules", doc.rules, [&](RuleDef& r, const YAML::Node& body) {
      if (body.IsScalar()) {  // `clear: clear(?o) if in_scene(?o), not on(_, ?o)`
        one_line_rule(text_of(body), r, d_);
        return;
      }
      for_each_entry(body, "rule key", kRuleKeys,
                     [&](const std::string& key, const YAML::Node&, const YAML::Node& value) {
                       if (key == "when") r.when = items(value, "when");
                       if (key == "then") r.then = single(value, "then", "on(?a, ?b)");
                       if (key == "replace") r.replace = flag(value, "replace");
                       if (key == "disable") r.disable = flag(value, "disable");
                       if (key == "rule") {
                         if (auto t = single(value, "rule", "clear(?o) if in_scene(?o)")) {
                           if (!r.when.empty() || r.then) {
                             d_.error(t->location,
                                      "rule '" + r.name +
                                          "' is written twice: 'rule:' says on one line what "
                                          "'when:' and 'then:' say");
                           }
                           one_line_rule(*t, r, d_);
                         }
                       }
                     });
      if (r.disable) {
        if (r.then || !r.when.empty() || r.replace)
          d_.error(r.location,
                   "rule '" + r.name +
                       "' says 'disable: true', which takes the included rule away: it has no "
                       "'when:', 'then:' or 'replace:' of its own",
                   r.name.size());
        return;
      }
      if (!r.then) d_.error(r.location, "rule '" + r.name + "' has no 'then:'", r.name.size());
      if (r.when.empty()) {
        d_.error(r.location, "rule '" + r.name + "' has no 'when:' conditions", r.name.size());
      }
    });
  }

  void updates(const YAML::Node& v, Document& doc) {
    named_section<UpdateDef>(v, "updates", doc.updates, [&](UpdateDef& u, const YAML::Node& body) {
      for_each_entry(body, "update key", kUpdateKeys,
                     [&](const std::string& key, const YAML::Node&, const YAML::Node& value) {
                       if (key == "on") u.on = single(value, "on", "seen(?o)");
                       if (key == "when") u.when = items(value, "when");
                       if (key == "do") u.actions = items(value, "do");
                       if (key == "else") u.otherwise = alternatives(value);
                       if (key == "replace") u.replace = flag(value, "replace");
                       if (key == "disable") u.disable = flag(value, "disable");
                     });
      if (u.disable) {
        if (u.on || !u.when.empty() || !u.actions.empty() || !u.otherwise.empty() || u.replace)
          d_.error(u.location,
                   "update '" + u.name +
                       "' says 'disable: true', which takes the included update away: it has "
                       "no 'on:', 'when:', 'do:', 'else:' or 'replace:' of its own",
                   u.name.size());
        return;
      }
      if (!u.on) d_.error(u.location, "update '" + u.name + "' has no 'on:' event", u.name.size());
      if (u.actions.empty()) {
        d_.error(u.location, "update '" + u.name + "' has no 'do:' actions", u.name.size());
      }
    });
  }

  // `else:` - a list of {when, do}, tried in order.
  std::vector<AlternativeDef> alternatives(const YAML::Node& v) {
    std::vector<AlternativeDef> out;
    if (!v.IsSequence()) {
      d_.error(where(v.Mark()),
               "'else:' takes a list of alternatives, each with 'do:' and perhaps 'when:'");
      return out;
    }
    for (const YAML::Node& entry : v) {
      AlternativeDef alt;
      alt.location = where(entry.Mark());
      if (!entry.IsMap()) {
        d_.error(alt.location, "an alternative of 'else:' needs 'do:' (and perhaps 'when:')");
        continue;
      }
      for_each_entry(entry, "alternative key", kAlternativeKeys,
                     [&](const std::string& key, const YAML::Node&, const YAML::Node& value) {
                       if (key == "when") alt.when = items(value, "when");
                       if (key == "do") alt.actions = items(value, "do");
                     });
      if (alt.actions.empty()) d_.error(alt.location, "this alternative has no 'do:' actions");
      out.push_back(std::move(alt));
    }
    return out;
  }

  const std::string& path_;
  const std::string& text_;
  Diagnostics& d_;
  std::vector<std::size_t> line_starts_;
};

}  // namespace

Document read_document(const std::string& path, const std::string& text, Diagnostics& diagnostics) {
  return Reader(path, text, diagnostics).read();
}

}  // namespace scenekb::rules::internal
