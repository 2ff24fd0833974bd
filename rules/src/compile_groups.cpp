// Groups of conditions and actions (`conditions:`, `actions:`): an item naming a group is its
// items, with the group's parameters replaced by the item's arguments and its other
// variables renamed for the use (`?ts` of `unseen(?o)` is `?ts@unseen`), so that two uses
// never share a variable by accident.
#include <algorithm>
#include <set>

#include "compiler.h"

namespace scenekb::rules::internal {

namespace {

// How deep groups may use groups: deeper is almost certainly a mistake, and every level
// copies the items.
constexpr int kMaxGroupDepth = 16;

const GroupDef* find_group(const std::vector<GroupDef>& groups, const std::string& name) {
  auto it =
      std::find_if(groups.begin(), groups.end(), [&](const GroupDef& g) { return g.name == name; });
  return it == groups.end() ? nullptr : &*it;
}

// The variables of one use of a group: parameters to the arguments, the rest renamed.
class Substitution {
 public:
  Substitution(const GroupDef& g, const Node& use, int serial) : group_(g), use_(use) {
    suffix_ = "@" + g.name + (serial > 1 ? std::to_string(serial) : "");
  }

  void apply(Node& n) const {
    if (n.kind == Node::Kind::kVariable) {
      rename(n);
      return;
    }
    for (Node& a : n.args) apply(a);
  }

  // A variable that an item binds by name (`let ?v = ...`): a parameter must be given a
  // variable, which it then names.
  std::string variable(const std::string& v) const {
    const auto p = parameter(v);
    if (!p) return v + suffix_;
    const Node& arg = use_.args[*p];
    return arg.kind == Node::Kind::kVariable ? arg.name : v + suffix_;
  }

  void apply(Condition& c) const {
    apply(c.node);
    if (c.kind == Condition::Kind::kLet || c.kind == Condition::Kind::kAggregate) {
      c.variable = variable(c.variable);
    }
    if (c.kind == Condition::Kind::kAggregate) {
      apply(c.witness);
      for (Condition& inner : c.conditions) apply(inner);
    }
  }

  // `add_object(new ?obj)`: the first `create` of the group that names the parameter makes
  // the fresh identifier; every other use of it is the identifier made.
  void apply(ActionSyntax& a) const {
    creating_ = a.kind == ActionSyntax::Kind::kCreate;
    for (Node* n : {&a.target, &a.value, &a.low, &a.high}) apply(*n);
    creating_ = false;
  }

 private:
  std::optional<std::size_t> parameter(const std::string& v) const {
    auto it = std::find(group_.parameters.begin(), group_.parameters.end(), v);
    if (it == group_.parameters.end()) return std::nullopt;
    return static_cast<std::size_t>(it - group_.parameters.begin());
  }

  void rename(Node& n) const {
    if (const auto p = parameter(n.name)) {
      const Node& arg = use_.args[*p];
      const std::string label = n.label;  // `at=?p`: the field it is given by, kept
      const SourceLocation label_location = n.label_location;
      const bool fresh = arg.kind == Node::Kind::kCall && arg.name == "new" && arg.args.size() == 1;
      if (fresh && (!creating_ || made_.count(*p) > 0)) {
        n = arg.args.front();  // the identifier made
      } else {
        if (fresh) made_.insert(*p);
        n = arg;
      }
      n.label = label;
      n.label_location = label_location;
      return;
    }
    n.name += suffix_;
  }

  const GroupDef& group_;
  const Node& use_;
  std::string suffix_;
  mutable bool creating_ = false;
  mutable std::set<std::size_t> made_;  // parameters given `new ?v` whose identifier is made
};

}  // namespace

// The conditions of `when`, groups expanded in place.
std::vector<Condition> Compiler::expanded_conditions(const std::vector<Text>& when, bool& ok) {
  std::vector<Condition> out;
  for (const Text& t : when) {
    std::vector<SyntaxError> errors;
    auto c = parse_condition(t, errors);
    report(errors);
    if (!c) {
      ok = false;
      continue;
    }
    expand_condition(std::move(*c), out, 0, ok);
  }
  return out;
}

void Compiler::expand_condition(Condition c, std::vector<Condition>& out, int depth, bool& ok) {
  if (c.kind == Condition::Kind::kAggregate) {
    std::vector<Condition> inner;
    for (Condition& x : c.conditions) expand_condition(std::move(x), inner, depth, ok);
    c.conditions = std::move(inner);
    out.push_back(std::move(c));
    return;
  }
  const bool call = c.node.kind == Node::Kind::kCall && !c.node.infix;
  const GroupDef* g = call && preds_.count(c.node.name) == 0 && function(c.node.name) == nullptr
                          ? find_group(m_.condition_groups, c.node.name)
                          : nullptr;
  if (g == nullptr) {
    out.push_back(std::move(c));
    return;
  }
  if (c.kind == Condition::Kind::kNegated) {
    d_.error(c.location,
             "'not' of a group of conditions: derive what the group says with a rule, and "
             "negate that",
             c.node.length + 4);
    ok = false;
    return;
  }
  if (c.kind != Condition::Kind::kTest) {
    out.push_back(std::move(c));
    return;
  }
  if (!group_use_fits(*g, c.node, depth)) {
    ok = false;
    unknown_patterns_.push_back(c.node);  // its variables count as bound: one error
    return;
  }
  const Substitution s(*g, c.node, ++group_uses_[g->name]);
  for (const Text& t : g->items) {
    std::vector<SyntaxError> errors;
    auto item = parse_condition(t, errors);
    report(errors);
    if (!item) {
      ok = false;
      continue;
    }
    s.apply(*item);
    expand_condition(std::move(*item), out, depth + 1, ok);
  }
}

bool Compiler::group_use_fits(const GroupDef& g, const Node& use, int depth) {
  if (depth >= kMaxGroupDepth) {
    d_.error(use.location,
             "groups used inside groups more than " + std::to_string(kMaxGroupDepth) +
                 " deep (does '" + g.name + "' use itself?)",
             use.length);
    return false;
  }
  if (use.args.size() != g.parameters.size()) {
    d_.error(use.location,
             "group '" + g.name + "' takes " + std::to_string(g.parameters.size()) + " argument" +
                 (g.parameters.size() == 1 ? "" : "s") + ", not " + std::to_string(use.args.size()),
             use.length);
    d_.note("'" + g.name + "' is defined at " + g.location.to_string());
    return false;
  }
  return true;
}

// The actions of `texts`, groups expanded in place. `report_errors`: false when only scanning.
std::vector<ActionSyntax> Compiler::expanded_actions(const std::vector<Text>& texts, bool& ok,
                                                     bool report_errors) {
  std::vector<ActionSyntax> out;
  for (const Text& t : texts) expand_action(t, nullptr, out, 0, ok, report_errors);
  return out;
}

void Compiler::expand_action(const Text& t, const void* substitution,
                             std::vector<ActionSyntax>& out, int depth, bool& ok,
                             bool report_errors) {
  const auto* s = static_cast<const Substitution*>(substitution);
  // A group's use is a call alone: `forget_object(?o)`.
  std::vector<SyntaxError> ignored;
  if (auto use = parse_pattern(t, ignored); use && preds_.count(use->name) == 0) {
    if (const GroupDef* g = find_group(m_.action_groups, use->name)) {
      if (s != nullptr) s->apply(*use);
      if (!report_errors) {
        if (depth >= kMaxGroupDepth || use->args.size() != g->parameters.size()) return;
      } else if (!group_use_fits(*g, *use, depth)) {
        ok = false;
        return;
      }
      const Substitution inner(*g, *use, ++group_uses_[g->name]);
      for (const Text& item : g->items) {
        expand_action(item, &inner, out, depth + 1, ok, report_errors);
      }
      return;
    }
  }
  std::vector<SyntaxError> errors;
  auto a = parse_action(t, errors);
  if (report_errors) report(errors);
  if (!a) {
    ok = false;
    return;
  }
  if (s != nullptr) s->apply(*a);
  out.push_back(std::move(*a));
}

}  // namespace scenekb::rules::internal
