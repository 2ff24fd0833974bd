// Reading rule files with their includes, merging them, and handing the result to the compiler.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "merged.h"
#include "read_file.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::rules {

const PredicateInfo* RuleSet::find_predicate(const std::string& name) const {
  for (const PredicateInfo& p : predicates_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

void RuleSet::declare(engine::Engine& engine) const {
  for (const PredicateInfo& p : predicates_) {
    engine.predicate(p.name, p.arity);
    if (p.key >= 0) engine.declare_functional(p.name, p.arity, p.key);
  }
}

void RuleSet::install(engine::Engine& engine) const {
  declare(engine);
  engine.add_rules(rules_);  // one stratification for all of them
  for (const engine::UpdateRule& u : updates_) engine.add_update_rule(u);
}

/// Reads files and includes, merges, compiles. A friend of RuleSet.
class Loader {
 public:
  explicit Loader(const LoadOptions& options) : options_(options) {}

  LoadResult load(const std::vector<std::string>& paths,
                  const std::map<std::string, std::string>* texts = nullptr) {
    texts_ = texts;
    for (const std::string& p : paths) {
      std::vector<std::string> chain;
      read(p, chain, {});
    }
    internal::MergedProgram program = merge();
    RuleSet set;
    set.files_ = program.files;
    const engine::Builtins defaults;
    const engine::Builtins& builtins = options_.builtins ? *options_.builtins : defaults;
    internal::compile_program(program, builtins, result_.diagnostics, set.rules_, set.updates_,
                              set.params_, set.predicates_);
    check_exports(set);
    if (!result_.diagnostics.has_errors()) verify(set, builtins);
    if (!result_.diagnostics.has_errors()) result_.rules = std::move(set);
    result_.diagnostics.sort();
    return std::move(result_);
  }

 private:
  // Reads `path` and, first, what it includes. `chain` is the include path that led here, for
  // cycle detection (one vector, pushed and popped: no copy per level); `from` is where the
  // include was written. Recursion is bounded by kMaxIncludeDepth.
  void read(const std::string& path, std::vector<std::string>& chain, const SourceLocation& from) {
    if (std::find(chain.begin(), chain.end(), path) != chain.end()) {
      std::string cycle;
      for (const std::string& c : chain) cycle += c + " -> ";
      result_.diagnostics.error(from, "include cycle: " + cycle + path);
      return;
    }
    if (chain.size() >= kMaxIncludeDepth) {
      result_.diagnostics.error(from, "includes nested too deeply (more than " +
                                          std::to_string(kMaxIncludeDepth) + " files deep)");
      return;
    }
    if (done_.count(path) > 0) return;  // read already
    std::optional<std::string> text;
    std::string why;
    if (texts_ != nullptr) {
      auto it = texts_->find(path);
      if (it != texts_->end()) text = it->second;
    }
    if (!text && options_.read_file) {
      text = options_.read_file(path);
    } else if (!text) {
      internal::FileText file = internal::read_file(path, options_.max_file_bytes);
      text = std::move(file.text);
      why = std::move(file.error);
    }
    if (!text) {
      result_.diagnostics.error(
          from.known() ? from : SourceLocation{path, 0, 0},
          "cannot read rule file '" + path + "'" + (why.empty() ? "" : ": " + why));
      return;
    }
    result_.sources.add(path, *text);
    internal::Document doc = internal::read_document(path, *text, result_.diagnostics);
    chain.push_back(path);
    for (const internal::Text& inc : doc.includes) {
      const std::filesystem::path base = std::filesystem::path(path).parent_path();
      const std::string target = (base / inc.text).lexically_normal().string();
      read(target, chain, inc.location);
    }
    chain.pop_back();
    done_.insert(path);
    documents_.push_back(std::move(doc));
  }

  static constexpr std::size_t kMaxIncludeDepth = 64;

  internal::MergedProgram merge() {
    internal::MergedProgram m;
    std::map<std::string, std::size_t> predicate_at;
    std::map<std::string, std::size_t> param_at;
    std::map<std::string, std::size_t> type_at;
    std::map<std::string, std::size_t> rule_at;
    std::map<std::string, std::size_t> update_at;
    for (internal::Document& doc : documents_) {
      m.files.push_back(doc.path);
      for (internal::PredicateDecl& p : doc.predicates) {
        auto it = predicate_at.find(p.name);
        if (it == predicate_at.end()) {
          predicate_at[p.name] = m.predicates.size();
          m.predicates.push_back(std::move(p));
          continue;
        }
        const internal::PredicateDecl& first = m.predicates[it->second];
        if (first.fields != p.fields || first.key != p.key || first.event != p.event) {
          result_.diagnostics.error(
              p.location, "'" + p.name + "' is declared differently than before", p.name.size());
          result_.diagnostics.note("first declared at " + first.location.to_string());
        }
      }
      for (auto* groups : {&doc.condition_groups, &doc.action_groups}) {
        auto& into = groups == &doc.condition_groups ? m.condition_groups : m.action_groups;
        for (internal::GroupDef& g : *groups) {
          auto twice = std::find_if(into.begin(), into.end(),
                                    [&](const internal::GroupDef& x) { return x.name == g.name; });
          if (twice != into.end()) {
            result_.diagnostics.error(g.location, "group '" + g.name + "' is defined already",
                                      g.name.size());
            result_.diagnostics.note("first defined at " + twice->location.to_string());
            continue;
          }
          into.push_back(std::move(g));
        }
      }
      for (internal::TypeDecl& t : doc.types) {
        auto it = type_at.find(t.name);
        if (it == type_at.end()) {
          type_at[t.name] = m.types.size();
          m.types.push_back(std::move(t));
          continue;
        }
        const internal::TypeDecl& first = m.types[it->second];
        const auto names = [](const std::vector<internal::Text>& of) {
          std::vector<std::string> out;
          out.reserve(of.size());
          for (const internal::Text& o : of) out.push_back(o.text);
          return out;
        };
        if (first.fields != t.fields || names(first.of) != names(t.of)) {
          result_.diagnostics.error(t.location,
                                    "type '" + t.name + "' is declared differently than before",
                                    t.name.size());
          result_.diagnostics.note("first declared at " + first.location.to_string());
        }
      }
      for (internal::ParamDef& p : doc.params) {
        auto it = param_at.find(p.name);
        if (it == param_at.end()) {
          param_at[p.name] = m.params.size();
          m.params.push_back(std::move(p));
        } else {
          // A later file overrides a value, that is what it is for; not its kind: a number
          // the rules compute with, made a word, would make every test of it false.
          const internal::ParamDef& first = m.params[it->second];
          const bool was_word = first.value.kind == internal::ParamValue::Kind::kSymbol;
          const bool is_word = p.value.kind == internal::ParamValue::Kind::kSymbol;
          if (was_word != is_word) {
            result_.diagnostics.error(
                p.location,
                "parameter '" + p.name + "' is " + (was_word ? "a word" : "a number") +
                    " where it is first given, and " + (is_word ? "a word" : "a number") + " here",
                p.name.size());
            result_.diagnostics.note("first given at " + first.location.to_string());
            continue;
          }
          m.params[it->second] = std::move(p);
        }
      }
      merge_named(doc.rules, m.rules, rule_at, "rule");
      merge_named(doc.updates, m.updates, update_at, "update");
    }
    // What a later file disabled is gone (in the order the rest was written).
    std::erase_if(m.rules, [](const internal::RuleDef& r) { return r.disable; });
    std::erase_if(m.updates, [](const internal::UpdateDef& u) { return u.disable; });
    return m;
  }

  template <class Def>
  void merge_named(std::vector<Def>& defs, std::vector<Def>& out,
                   std::map<std::string, std::size_t>& at, const char* what) {
    for (Def& d : defs) {
      auto it = at.find(d.name);
      if (d.disable) {
        // Takes the earlier one away; one of that name may be written again after it.
        if (it == at.end() || out[it->second].disable) {
          result_.diagnostics.error(
              d.location,
              std::string("'disable: true' but no earlier ") + what + " is named '" + d.name + "'",
              d.name.size());
          continue;
        }
        out[it->second] = std::move(d);
        continue;
      }
      if (it != at.end() && out[it->second].disable) {
        out[it->second] = std::move(d);
        continue;
      }
      if (it == at.end()) {
        if (d.replace) {
          result_.diagnostics.warning(
              d.location,
              std::string("'replace: true' but no earlier ") + what + " is named '" + d.name + "'",
              d.name.size());
        }
        at[d.name] = out.size();
        out.push_back(std::move(d));
        continue;
      }
      if (d.replace) {
        out[it->second] = std::move(d);
        continue;
      }
      result_.diagnostics.error(
          d.location, std::string("duplicate ") + what + " name '" + d.name + "'", d.name.size());
      result_.diagnostics.note("first defined at " + out[it->second].location.to_string() +
                               "; to change an included " + what + ", add 'replace: true'");
    }
  }

  // Each name of every `export:` section, once, in the order first written: a predicate the
  // files declare or derive, and no event (an event holds only while it is fired).
  void check_exports(RuleSet& set) {
    std::vector<std::string> names;
    names.reserve(set.predicates_.size());
    for (const PredicateInfo& p : set.predicates_) names.push_back(p.name);
    for (const internal::Document& doc : documents_) {
      for (const internal::Text& e : doc.exports) {
        const PredicateInfo* p = set.find_predicate(e.text);
        if (p == nullptr) {
          result_.diagnostics.error(e.location,
                                    "cannot export '" + internal::brief(e.text) +
                                        "': no rule derives it and it is not declared" +
                                        suggestion(e.text, names),
                                    e.text.size());
        } else if (p->role == PredicateInfo::Role::kEvent) {
          result_.diagnostics.error(
              e.location, "cannot export the event '" + e.text + "': it holds only while fired",
              e.text.size());
        } else if (std::find(set.exports_.begin(), set.exports_.end(), e.text) ==
                   set.exports_.end()) {
          set.exports_.push_back(e.text);
        }
      }
    }
  }

  // The checks above mirror the engine's; this is the safety net that keeps a load from
  // returning a set the engine would reject.
  void verify(RuleSet& set, const engine::Builtins& builtins) {
    engine::Engine scratch;
    scratch.builtins() = builtins;
    try {
      set.install(scratch);
    } catch (const engine::EngineError& e) {
      result_.diagnostics.error(e.location(), e.detail());
      return;
    }
    int top = 0;
    for (const PredicateInfo& p : set.predicates_) {
      if (auto id = scratch.find_predicate(p.name)) top = std::max(top, scratch.stratum(*id));
    }
    set.strata_ = top + 1;
  }

  const LoadOptions& options_;
  const std::map<std::string, std::string>* texts_ = nullptr;
  std::set<std::string> done_;
  std::vector<internal::Document> documents_;
  LoadResult result_;
};

LoadResult load_rule_files(const std::vector<std::string>& paths, const LoadOptions& options) {
  return Loader(options).load(paths);
}

LoadResult load_rule_text(const std::string& name, const std::string& text,
                          const LoadOptions& options) {
  const std::map<std::string, std::string> texts{{name, text}};
  return Loader(options).load({name}, &texts);
}

}  // namespace scenekb::rules
