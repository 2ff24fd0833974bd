// The compiler's updates: triggers, conditions and actions (create, forget, attribute changes).
#include <algorithm>

#include "compiler.h"
#include "scenekb/engine/syntax.h"

namespace scenekb::rules::internal {

std::optional<engine::UpdateRule> Compiler::compile_update(const UpdateDef& u) {
  bool ok = true;
  engine::UpdateRule out;
  out.name = u.name;
  out.location = u.location;
  Scope scope;
  records_.clear();
  failed_reads_.clear();
  group_uses_.clear();
  if (u.on) {
    // `on: +p(...)` / `on: -p(...)`: a fact going IN or OUT, not an event.
    Text on = *u.on;
    const std::size_t sign = on.text.find_first_not_of(" \t");
    if (sign != std::string::npos && (on.text[sign] == '+' || on.text[sign] == '-')) {
      out.on = on.text[sign] == '+' ? engine::UpdateRule::On::kIn : engine::UpdateRule::On::kOut;
      on.text[sign] = ' ';  // the pattern keeps its columns
    }
    std::vector<SyntaxError> errors;
    auto trigger = parse_pattern(on, errors);
    report(errors);
    const Pred* p = trigger ? pattern_predicate(*trigger) : nullptr;
    const bool change = out.on != engine::UpdateRule::On::kEvent;
    if (p != nullptr && !change && p->role != PredicateInfo::Role::kEvent) {
      d_.error(trigger->location,
               "'" + trigger->name +
                   "' is not an event; declare it under 'events:' to trigger updates with "
                   "it, or write '+" +
                   trigger->name + "(...)' or '-" + trigger->name +
                   "(...)' for a fact of it going in or out",
               trigger->name.size());
      p = nullptr;
    } else if (p != nullptr && change && p->role == PredicateInfo::Role::kEvent) {
      d_.error(trigger->location,
               "'" + trigger->name +
                   "' is an event: it triggers updates when fired (write it "
                   "without '" +
                   (out.on == engine::UpdateRule::On::kIn ? "+" : "-") + "')",
               trigger->name.size());
      p = nullptr;
    }
    if (p == nullptr) {
      ok = false;
      if (trigger) {  // its variables count as bound: one mistake, one error
        for (const Node& a : trigger->args) {
          if (a.kind == Node::Kind::kVariable) scope[a.name].bound = true;
        }
      }
    } else if (auto t = pattern(*trigger, *p, scope, true)) {
      out.trigger = std::move(*t);
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  // Each branch has the trigger's variables and its own conditions' variables (and records).
  const Scope triggered = scope;
  const auto trigger_records = records_;
  if (!branch(u.when, u.actions, scope, out)) ok = false;
  for (const AlternativeDef& alt : u.otherwise) {
    engine::UpdateRule compiled;  // only its conditions and actions
    Scope own = triggered;
    records_ = trigger_records;
    if (!branch(alt.when, alt.actions, own, compiled)) ok = false;
    out.otherwise.push_back({std::move(compiled.conditions), std::move(compiled.actions),
                             alt.location, std::move(compiled.fresh)});
  }
  if (!ok) return std::nullopt;
  return out;
}

bool Compiler::branch(const std::vector<Text>& when, const std::vector<Text>& actions_text,
                      Scope& scope, engine::UpdateRule& out) {
  bool ok = true;
  std::vector<Item> items = conditions(when, ok);
  // Attributes read by the actions' values are read by the conditions.
  std::set<std::string> added;
  attribute_reads(items, added);
  {
    const auto uses = group_uses_;  // the actions are expanded again below, named the same
    bool scanned = true;            // problems are reported when the actions are compiled
    for (ActionSyntax& a : expanded_actions(actions_text, scanned, false)) {
      for (Node* v : {&a.value, &a.low, &a.high}) attribute_reads(*v, items, added);
    }
    group_uses_ = uses;
  }
  std::erase_if(items, [&](const Item& item) {
    if (item.condition.kind != Condition::Kind::kAggregate) return false;
    d_.error(item.condition.location,
             "aggregates are for rules: derive the value with a rule, and read it here",
             item.condition.length);
    ok = false;
    return true;
  });
  if (!body(items, scope, out.conditions)) ok = false;
  if (!actions(actions_text, scope, out)) ok = false;
  return ok;
}

// `new ?o` in an action: ?o becomes a fresh identifier of this match (named after the
// variable: `new ?obj` makes obj1, obj2, ...), and a plain variable for every action.
bool Compiler::fresh_identifiers(ActionSyntax& a, Scope& scope, engine::UpdateRule& out) {
  bool ok = true;
  std::vector<Node*> stack{&a.target, &a.value, &a.low, &a.high};
  while (!stack.empty()) {
    Node* n = stack.back();
    stack.pop_back();
    if (n->kind == Node::Kind::kCall && n->name == "new" && n->args.size() == 1 &&
        n->args[0].kind == Node::Kind::kVariable) {
      const Node v = n->args[0];
      const bool creates = a.kind == ActionSyntax::Kind::kCreate && n != &a.target;
      if (!creates || !engine::is_identifier(v.name) || (v.name[0] >= '0' && v.name[0] <= '9')) {
        d_.error(n->location,
                 creates ? "a fresh identifier is named after its variable, which must start "
                           "with a letter"
                         : "'new ?" + v.name +
                               "' makes a fresh identifier, which only 'create' can introduce",
                 n->length);
        ok = false;
        scope[v.name].bound = true;  // one mistake, one error
      } else if (scope.count(v.name) > 0 && scope[v.name].bound) {
        d_.error(v.location,
                 "?" + v.name + " already has a value here: 'new' needs a variable of its own",
                 v.length);
        ok = false;
      } else {
        scope[v.name] = {Type::kSymbol, true, v.location};
        // Named after the variable as written (an action group's is renamed `obj@group`).
        out.fresh.push_back({v.name, v.name.substr(0, v.name.find('@'))});
      }
      *n = v;
      continue;
    }
    for (Node& child : n->args) stack.push_back(&child);
  }
  return ok;
}

bool Compiler::actions(const std::vector<Text>& texts, Scope& scope, engine::UpdateRule& out) {
  bool ok = true;
  context_ = "in an action";
  std::vector<Attribute> attributes;
  // Parsed first: a fresh identifier may be introduced by any action and used by all.
  std::vector<ActionSyntax> parsed = expanded_actions(texts, ok, true);
  for (ActionSyntax& a : parsed) {
    if (!fresh_identifiers(a, scope, out)) ok = false;
  }
  for (const ActionSyntax& action : parsed) {
    const ActionSyntax* a = &action;
    if (a->kind == ActionSyntax::Kind::kCreate || a->kind == ActionSyntax::Kind::kForget) {
      if (!fact_action(*a, scope, out)) ok = false;
    } else if (!attribute_action(*a, scope, attributes, out)) {
      ok = false;
    }
  }
  for (Attribute& attr : attributes) {
    engine::Action action;
    action.kind = engine::Action::Kind::kAssert;
    action.predicate = attr.predicate->name;
    action.args = attr.keys;
    action.args.push_back(attr.value ? *attr.value : ev(attr.current));
    action.location = attr.location;
    action.previous = attr.current;  // read: the change is relative to the old value
    out.actions.push_back(std::move(action));
  }
  return ok;
}

const Pred* Compiler::premise_predicate(Node& target, bool create) {
  const char* verb = create ? "create" : "forget";
  const Pred* p = pattern_predicate(target, create);
  if (p == nullptr) return nullptr;
  if (p->name == kClock) {
    d_.error(target.location, "'now' is the clock: only an event's time sets it",
             target.name.size());
    return nullptr;
  }
  if (p->role != PredicateInfo::Role::kPremise) {
    d_.error(target.location,
             "'" + target.name + "' is " +
                 (p->role == PredicateInfo::Role::kEvent ? "an event" : "derived by rules") +
                 ": updates " + verb + " premises, facts declared under 'predicates:'",
             target.name.size());
    return nullptr;
  }
  return p;
}

bool Compiler::fact_action(const ActionSyntax& written, Scope& scope, engine::UpdateRule& out) {
  const bool create = written.kind == ActionSyntax::Kind::kCreate;
  ActionSyntax a = written;  // its fact's arguments, by field, become positional
  const Pred* p = premise_predicate(a.target, create);
  if (p == nullptr) return false;
  engine::Action action;
  action.kind = create ? engine::Action::Kind::kAssert : engine::Action::Kind::kRetract;
  action.predicate = p->name;
  action.location = a.location;
  bool ok = true;
  for (std::size_t i = 0; i < a.target.args.size(); ++i) {
    const Node& arg = a.target.args[i];
    if (arg.kind == Node::Kind::kWildcard) {
      if (create) {
        d_.error(arg.location,
                 "'_' (anything) cannot appear in a created fact: give every argument");
        ok = false;
      }
      action.args.emplace_back(std::nullopt);
      continue;
    }
    Type t = Type::kAny;
    auto e = expression(arg, scope, t);
    if (!e) {
      ok = false;
      continue;
    }
    const Type declared = i < p->types.size() ? of(p->types[i]) : Type::kAny;
    if (declared != Type::kAny && t != Type::kAny && t != declared) {
      check_constant(arg, t, declared);
      ok = false;
    }
    action.args.emplace_back(std::move(*e));
  }
  if (!ok) return false;
  out.actions.push_back(std::move(action));
  return true;
}

bool Compiler::attribute_action(const ActionSyntax& a, Scope& scope,
                                std::vector<Attribute>& attributes, engine::UpdateRule& out) {
  const Node& target = a.target;
  auto it = preds_.find(target.name);
  if (it == preds_.end()) {
    d_.error(target.location,
             "unknown attribute '" + target.name + "'" + suggestion(target.name, predicate_names()),
             target.name.size());
    return false;
  }
  const Pred& p = it->second;
  if (p.name == kClock) {
    d_.error(target.location, "'now' is the clock: only an event's time sets it",
             target.name.size());
    return false;
  }
  const auto keys = static_cast<int>(target.args.size());
  if (p.role != PredicateInfo::Role::kPremise || p.key != keys || p.arity != keys + 1) {
    d_.error(target.location,
             "'" + target.name +
                 "(...)' is not an attribute: an attribute is a predicate declared "
                 "with 'key: " +
                 std::to_string(keys) +
                 "' and one value after the key, e.g. confidence: {args: "
                 "[symbol, number], key: 1}",
             target.length);
    return false;
  }
  if (!p.types.empty() && p.types.back() == ArgType::kSymbol &&
      a.kind != ActionSyntax::Kind::kSet) {
    d_.error(target.location,
             "type error: '" + target.name + "' holds a symbol; only '=' can change it",
             target.length);
    return false;
  }
  const std::string key_text = to_text(target);
  auto attr = std::find_if(attributes.begin(), attributes.end(),
                           [&](const Attribute& x) { return x.key_text == key_text; });
  if (attr == attributes.end()) {
    Attribute fresh;
    fresh.key_text = key_text;
    fresh.predicate = &p;
    fresh.location = a.location;
    bool ok = true;
    for (const Node& k : target.args) {
      Type t = Type::kAny;
      auto e = expression(k, scope, t);
      if (!e) {
        ok = false;
        continue;
      }
      fresh.keys.emplace_back(std::move(*e));
    }
    if (!ok) return false;
    attributes.push_back(std::move(fresh));
    attr = attributes.end() - 1;
  }
  // The value before this action: the chained one, or the stored one (read by a condition).
  auto before = [&]() -> Expr {
    if (attr->value) return *attr->value;
    if (attr->current.empty()) {
      attr->current = "__" + target.name + "_" + std::to_string(attributes.size()) + "_" +
                      std::to_string(out.conditions.size());
      engine::Pattern read;
      read.predicate = target.name;
      read.location = target.location;
      for (const Node& k : target.args) {
        auto arg = pattern_arg(k, Type::kAny, scope, false, false);
        read.args.push_back(arg ? *arg : engine::any());
      }
      read.args.push_back(engine::var(attr->current));
      engine::Literal l = engine::Literal::positive(std::move(read));
      l.location = a.location;
      out.conditions.push_back(std::move(l));
    }
    return ev(attr->current);
  };
  auto number = [&](const Node& n) -> std::optional<Expr> {
    Type t = Type::kAny;
    auto e = expression(n, scope, t);
    if (e && (t == Type::kSymbol || t == Type::kBool)) {
      d_.error(n.location, "type error: '" + to_text(n) + "' is " + type_name(t) + ", not a number",
               n.length);
      return std::nullopt;
    }
    return e;
  };
  switch (a.kind) {
    case ActionSyntax::Kind::kSet: {
      Type t = Type::kAny;
      auto e = expression(a.value, scope, t);
      if (!e) return false;
      attr->value = std::move(*e);
      return true;
    }
    case ActionSyntax::Kind::kAdd:
    case ActionSyntax::Kind::kSubtract: {
      auto e = number(a.value);
      if (!e) return false;
      Expr b = before();
      attr->value = a.kind == ActionSyntax::Kind::kAdd ? b + *e : b - *e;
      return true;
    }
    case ActionSyntax::Kind::kClamp: {
      auto low = number(a.low);
      auto high = number(a.high);
      if (!low || !high) return false;
      // Bounds known when the file is read (numbers, parameters) must be in order, or every
      // value would end up at the upper one.
      auto known = [](const Expr& e) -> std::optional<double> {
        if (e.kind() != Expr::Kind::kConstant || e.constant_value().is_symbol()) return {};
        const Constant& c = e.constant_value();
        return c.is_int() ? static_cast<double>(c.int_value()) : c.float_value();
      };
      if (auto lo = known(*low), hi = known(*high); lo && hi && *lo > *hi) {
        d_.error(a.low.location,
                 "clamp between " + to_text(a.low) + " and " + to_text(a.high) +
                     ": the lower bound is above the upper one",
                 a.high.location.column > a.low.location.column
                     ? static_cast<std::size_t>(a.high.location.column - a.low.location.column) +
                           a.high.length
                     : a.low.length);
        return false;
      }
      Expr b = before();
      attr->value = Expr::call("min", {Expr::call("max", {b, *low}), *high});
      return true;
    }
    case ActionSyntax::Kind::kCreate:
    case ActionSyntax::Kind::kForget:
      break;
  }
  return false;
}
}  // namespace scenekb::rules::internal
