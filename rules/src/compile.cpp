// Checking a merged rule program and compiling it to engine rules: the vocabulary, rules and
// strata. Every check reports and goes on, so one run lists every problem: unknown names,
// arities, unbound variables, types, unused parameters, recursion through negation.
#include <algorithm>
#include <cctype>

#include "compiler.h"
#include "scenekb/engine/engine.h"
#include "scenekb/engine/syntax.h"

namespace scenekb::rules::internal {

void Compiler::run(std::vector<engine::Rule>& rules, std::vector<engine::UpdateRule>& updates,
                   std::vector<Param>& params, std::vector<PredicateInfo>& predicates) {
  for (const ParamDef& p : m_.params) params_[p.name] = &p;
  mark_referenced_params();
  declare_types();
  declare_predicates();
  declare_views();
  parse_heads();
  for (std::size_t i = 0; i < m_.rules.size(); ++i) {
    if (auto r = compile_rule(m_.rules[i], heads_[i])) rules.push_back(std::move(*r));
  }
  for (const UpdateDef& u : m_.updates) {
    if (auto c = compile_update(u)) updates.push_back(std::move(*c));
  }
  check_negation_cycles();
  for (const ParamDef& p : m_.params) {
    if (used_params_.count(p.name) == 0) {
      d_.warning(p.location, "parameter '" + p.name + "' is not used by any rule", p.name.size());
    }
    params.push_back({p.name, constant(p.value), p.location});
  }
  for (const auto& [name, p] : preds_) {
    std::vector<PredicateInfo::Type> types;
    types.reserve(p.types.size());
    for (ArgType t : p.types) {
      types.push_back(t == ArgType::kNumber   ? PredicateInfo::Type::kNumber
                      : t == ArgType::kSymbol ? PredicateInfo::Type::kSymbol
                                              : PredicateInfo::Type::kAny);
    }
    predicates.push_back({p.name, p.arity, p.role, p.key, p.location, std::move(types)});
  }
}

// A parameter written anywhere counts as used, even in an item that fails to compile: the
// warning is about parameters nothing refers to.
void Compiler::mark_referenced_params() {
  auto scan = [&](const Text& t) {
    const std::string& s = t.text;
    for (std::size_t i = s.find('$'); i != std::string::npos; i = s.find('$', i + 1)) {
      std::size_t j = i + 1;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) != 0 || s[j] == '_'))
        ++j;
      used_params_.insert(s.substr(i + 1, j - i - 1));
    }
  };
  for (const RuleDef& r : m_.rules) {
    for (const Text& t : r.when) scan(t);
    if (r.then) scan(*r.then);
  }
  for (const auto* groups : {&m_.condition_groups, &m_.action_groups}) {
    for (const GroupDef& g : *groups) {
      for (const Text& t : g.items) scan(t);
    }
  }
  for (const UpdateDef& u : m_.updates) {
    for (const Text& t : u.when) scan(t);
    for (const Text& t : u.actions) scan(t);
    for (const AlternativeDef& alt : u.otherwise) {
      for (const Text& t : alt.when) scan(t);
      for (const Text& t : alt.actions) scan(t);
    }
    if (u.on) scan(*u.on);
  }
}

std::vector<std::string> Compiler::predicate_names() const {
  std::vector<std::string> out;
  out.reserve(preds_.size());
  for (const auto& [name, p] : preds_) out.push_back(name);
  return out;
}

void Compiler::declare_predicates() {
  // The clock (EngineOptions::clock): every event with a time sets `now(t)` first.
  Pred clock;
  clock.name = kClock;
  clock.arity = 1;
  clock.key = 0;
  clock.types = {ArgType::kNumber};
  preds_[clock.name] = clock;
  for (const PredicateDecl& decl : m_.predicates) {
    if (decl.name == kClock) {
      d_.error(decl.location,
               "'now' is the clock: each event with a time sets now(t), and rules read it; "
               "choose another name",
               decl.name.size());
      continue;
    }
    if (const std::string problem = engine::predicate_name_problem(decl.name); !problem.empty()) {
      d_.error(decl.location, problem, decl.name.size());
      continue;
    }
    if (builtins_.is_core(decl.name)) {
      d_.error(decl.location,
               "'" + decl.name + "' is the name of a built-in function; choose another name",
               decl.name.size());
      continue;
    }
    if (type_decls_.count(decl.name) > 0) {
      d_.error(decl.location,
               "'" + decl.name + "' is the name of a type (declared at " +
                   type_decls_.at(decl.name)->location.to_string() + "); choose another name",
               decl.name.size());
      continue;
    }
    Pred p;
    p.name = decl.name;
    p.role = decl.event ? PredicateInfo::Role::kEvent : PredicateInfo::Role::kPremise;
    p.location = decl.location;
    p.key_fields = decl.key;
    bool ok = true;
    for (const FieldDecl& fd : decl.fields) {
      Field f;
      std::vector<std::string> resolving;
      if (!resolve_field(fd, f, resolving)) {
        // Declared anyway, with what is known, so that its uses are not errors too.
        f = Field{fd.name, ArgType::kAny, nullptr, 1, fd.location};
      }
      if (f.record != nullptr) {
        leaf_types(*f.record, p.types);
      } else {
        p.types.push_back(f.scalar);
      }
      if (static_cast<int>(p.fields.size()) + 1 == decl.key)
        p.key = static_cast<int>(p.types.size());
      p.fields.push_back(std::move(f));
    }
    if (decl.key == 0) p.key = 0;
    p.arity = static_cast<int>(p.types.size());
    if (p.arity > engine::Engine::kMaxArity) {
      d_.error(decl.location,
               "'" + decl.name + "' has " + std::to_string(p.arity) +
                   " arguments once its records are spread out; a predicate has at most " +
                   std::to_string(engine::Engine::kMaxArity),
               decl.name.size());
      ok = false;
    }
    if (!ok) continue;
    preds_[p.name] = std::move(p);
  }
}

// Heads first: a rule may use a predicate that a later rule derives.
void Compiler::parse_heads() {
  heads_.resize(m_.rules.size());
  for (std::size_t i = 0; i < m_.rules.size(); ++i) {
    const RuleDef& r = m_.rules[i];
    if (!r.then) continue;
    std::vector<SyntaxError> errors;
    heads_[i] = parse_pattern(*r.then, errors);
    report(errors);
    if (!heads_[i]) continue;
    const Node& h = *heads_[i];
    auto it = preds_.find(h.name);
    const int arity = static_cast<int>(h.args.size());
    if (it == preds_.end()) {
      if (const std::string problem = engine::predicate_name_problem(h.name); !problem.empty()) {
        d_.error(h.location, problem, h.name.size());
        heads_[i].reset();
        continue;
      }
      if (builtins_.is_core(h.name)) {
        d_.error(h.location,
                 "'" + h.name + "' is a built-in function, not a predicate a rule can derive",
                 h.name.size());
        heads_[i].reset();
        continue;
      }
      Pred p;
      p.name = h.name;
      p.arity = arity;
      p.role = PredicateInfo::Role::kDerived;
      p.location = h.location;
      preds_[h.name] = std::move(p);
      continue;
    }
    Pred& p = it->second;
    if (p.role == PredicateInfo::Role::kEvent) {
      d_.error(h.location,
               "'" + h.name + "' is an event: it is given by whoever fires it, never derived",
               h.name.size());
      heads_[i].reset();
    } else if (p.arity != arity) {
      arity_error(h, p);
      heads_[i].reset();
    } else if (p.role == PredicateInfo::Role::kPremise) {
      // A predicate is either given (declared, asserted by facts and updates) or derived.
      d_.error(h.location,
               "'" + h.name +
                   "' is declared under 'predicates:' as a premise, so no rule can derive " +
                   "it (a predicate is either asserted or derived)",
               h.name.size());
      d_.note("declared at " + p.location.to_string() +
              "; to derive it, remove the declaration (or derive a predicate of another name)");
      heads_[i].reset();
    }
  }
}

void Compiler::arity_error(const Node& call, const Pred& p) {
  d_.error(call.location,
           "'" + p.name + "' takes " + std::to_string(p.arity) + " argument" +
               (p.arity == 1 ? "" : "s") + ", not " + std::to_string(call.args.size()),
           call.length);
  d_.note("'" + p.name + "' is " +
          (p.role == PredicateInfo::Role::kDerived ? "derived at " : "declared at ") +
          p.location.to_string());
}

// A domain's function is hidden by a predicate of the same name: a function added to the
// domain later must not break a rule file that already uses the name. (The core functions'
// names cannot be predicates.)
const engine::Builtins::Entry* Compiler::function(const std::string& name) const {
  if (!builtins_.is_core(name) && preds_.count(name) > 0) return nullptr;
  return builtins_.find(name);
}

void Compiler::report(const std::vector<SyntaxError>& errors) {
  for (const SyntaxError& e : errors) d_.error(e.location, e.message, e.length);
}

// Parses and classifies `when:` items.
std::vector<Compiler::Item> Compiler::conditions(const std::vector<Text>& when, bool& ok) {
  std::vector<Item> out;
  for (Condition& c : expanded_conditions(when, ok)) {
    Item item{std::move(c), nullptr, {}, {}};
    if (classify(item, unknown_patterns_, false)) {
      out.push_back(std::move(item));
    } else {
      ok = false;
      // A faulty aggregate still gives its variable a value, so that the one error is not
      // followed by one for each use of it.
      if (item.condition.kind == Condition::Kind::kAggregate) {
        for (Node& call : item.unknown) unknown_patterns_.push_back(std::move(call));
        unknown_patterns_.push_back(item.condition.witness);
        unknown_patterns_.back().kind = Node::Kind::kCall;
        Node result;
        result.kind = Node::Kind::kVariable;
        result.name = item.condition.variable;
        unknown_patterns_.back().args = {result};
      }
    }
  }
  return out;
}

// A call alone is a pattern when its name is a predicate, a test when it is a function. An
// unknown pattern goes to `unknown` (its variables then count as bound, so one unknown name
// is one error, not one per use).
bool Compiler::classify(Item& item, std::vector<Node>& unknown, bool inside_aggregate) {
  Condition& cond = item.condition;
  if (cond.kind == Condition::Kind::kAggregate) {
    if (inside_aggregate) {
      d_.error(cond.location, "an aggregate cannot contain another aggregate", cond.length);
      return false;
    }
    bool ok = true;
    for (Condition& inner : cond.conditions) {
      Item part{std::move(inner), nullptr, {}, {}};
      if (classify(part, item.unknown, true)) {
        item.inner.push_back(std::move(part));
      } else {
        ok = false;
      }
    }
    cond.conditions.clear();
    return ok;
  }
  // A bare name of a predicate without arguments (`handempty`, as a head writes it) is that
  // predicate's pattern, not a symbol to test.
  if ((cond.kind == Condition::Kind::kTest || cond.kind == Condition::Kind::kNegated) &&
      cond.node.kind == Node::Kind::kSymbol) {
    if (auto it = preds_.find(cond.node.name); it != preds_.end() && it->second.arity == 0) {
      cond.node.kind = Node::Kind::kCall;
      cond.node.args.clear();
    }
  }
  const bool lone_call = cond.node.kind == Node::Kind::kCall && !cond.node.infix &&
                         cond.node.name != "not" && cond.node.name != "neg";
  if (cond.kind == Condition::Kind::kTest && lone_call && function(cond.node.name) == nullptr) {
    cond.kind = Condition::Kind::kPattern;
  }
  if (cond.kind == Condition::Kind::kNegated && function(cond.node.name) != nullptr) {
    // `not f(...)`: logical not of a function's value.
    Node negation;
    negation.kind = Node::Kind::kCall;
    negation.name = "not";
    negation.location = cond.location;
    negation.length = cond.node.length + 4;
    negation.args.push_back(std::move(cond.node));
    cond.node = std::move(negation);
    cond.kind = Condition::Kind::kTest;
  }
  if (cond.kind == Condition::Kind::kPattern || cond.kind == Condition::Kind::kNegated) {
    item.predicate = pattern_predicate(cond.node);
    if (item.predicate == nullptr) {
      if (cond.kind == Condition::Kind::kPattern) unknown.push_back(cond.node);
      return false;
    }
    // An event holds while it is fired: rules may derive from what it carries, and the
    // updates it triggers see those conclusions.
  }
  return true;
}

// Binds the variables of positive patterns and lets, then converts every item.
bool Compiler::body(std::vector<Item>& items, Scope& scope, std::vector<engine::Literal>& out) {
  const bool ok = body(items, unknown_patterns_, scope, out);
  unknown_patterns_.clear();
  return ok;
}

bool Compiler::body(std::vector<Item>& items, const std::vector<Node>& unknown, Scope& scope,
                    std::vector<engine::Literal>& out) {
  // Every literal keeps the location of the item it came from, for explain and why-not.
  auto emit = [&out](engine::Literal l, const SourceLocation& at) {
    l.location = at;
    out.push_back(std::move(l));
  };
  bool ok = unknown.empty();
  for (const Node& call : unknown) {
    for (const Node& a : call.args) {
      if (a.kind == Node::Kind::kVariable) scope[a.name].bound = true;
    }
  }
  std::vector<std::optional<engine::Pattern>> positives(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].condition.kind != Condition::Kind::kPattern) continue;
    positives[i] = pattern(items[i].condition.node, *items[i].predicate, scope, true);
    if (!positives[i]) ok = false;
  }
  // Lets bind in order of dependency; a let may use another let's variable.
  // An aggregate binds its result, and the variables its patterns and lets bind: those the
  // rest of the rule uses are its group, bound for the rule too.
  for (Item& item : items) {
    if (item.condition.kind != Condition::Kind::kAggregate) continue;
    for (const Node& call : item.unknown) {
      for (const Node& a : call.args) {
        if (a.kind == Node::Kind::kVariable) scope[a.name].bound = true;
      }
    }
    for (const Item& part : item.inner) {
      const Condition& pc = part.condition;
      if (pc.kind == Condition::Kind::kLet && !scope[pc.variable].bound) {
        scope[pc.variable] = {Type::kAny, true, pc.variable_location};
      }
      if (pc.kind != Condition::Kind::kPattern) continue;
      for (const Node& a : pc.node.args) {
        if (a.kind == Node::Kind::kVariable && !scope[a.name].bound) {
          scope[a.name] = {Type::kAny, true, a.location};
        }
      }
    }
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].condition.kind == Condition::Kind::kLet ||
        items[i].condition.kind == Condition::Kind::kAggregate) {
      VarInfo& v = scope[items[i].condition.variable];
      if (!v.bound) {
        v.bound = true;
        v.type = Type::kAny;
        v.first_use = items[i].condition.variable_location;
      }
    }
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    Condition& c = items[i].condition;
    switch (c.kind) {
      case Condition::Kind::kPattern: {
        if (!positives[i]) break;
        emit(engine::Literal::positive(std::move(*positives[i])), c.location);
        break;
      }
      case Condition::Kind::kNegated: {
        auto p = negated(c.node, *items[i].predicate, scope);
        if (!p) {
          ok = false;
          break;
        }
        emit(engine::Literal::negated(std::move(*p)), c.location);
        break;
      }
      case Condition::Kind::kTest: {
        context_ = "in a test";
        lowered_ = false;
        auto e = test(c.node, scope);
        if (!e) {
          ok = false;
          break;
        }
        engine::Literal l = engine::Literal::test(std::move(*e));
        // Shown as written where records were spread (`distance(?p, pose(?o).at)`), with the
        // values of its parameters, as every test is shown.
        if (lowered_) l.text = written_text(c.node);
        emit(std::move(l), c.location);
        break;
      }
      case Condition::Kind::kLet: {
        context_ = "in a 'let'";
        Type t = Type::kAny;
        auto e = expression(c.node, scope, t);
        if (!e) {
          ok = false;
          break;
        }
        scope[c.variable].type = t;
        emit(engine::Literal::assign(c.variable, std::move(*e)), c.location);
        break;
      }
      case Condition::Kind::kAggregate: {
        auto l = aggregate(items[i], scope);
        if (!l) {
          ok = false;
          break;
        }
        emit(std::move(*l), c.location);
        break;
      }
    }
  }
  return ok;
}

// `let ?v = op(...)`: its conditions have a scope of their own, so every variable they use
// must get its value inside (the engine needs the group bound by the aggregate's own
// patterns); the result is bound outside.
std::optional<engine::Literal> Compiler::aggregate(Item& item, Scope& scope) {
  const Condition& c = item.condition;
  Scope inner;
  engine::Aggregate a;
  in_aggregate_ = true;
  bool ok = body(item.inner, item.unknown, inner, a.body);
  static const std::map<std::string, engine::Aggregate::Op> kOps = {
      {"count", engine::Aggregate::Op::kCount},   {"sum", engine::Aggregate::Op::kSum},
      {"min", engine::Aggregate::Op::kMin},       {"max", engine::Aggregate::Op::kMax},
      {"argmin", engine::Aggregate::Op::kArgMin}, {"argmax", engine::Aggregate::Op::kArgMax}};
  a.op = kOps.at(c.op);
  Type value_type = Type::kAny;
  if (c.has_value) {
    context_ = "in the value of an aggregate";
    auto e = expression(c.node, inner, value_type);
    if (!e) {
      ok = false;
    } else {
      a.value = std::move(*e);
      if (a.op == engine::Aggregate::Op::kSum &&
          (value_type == Type::kSymbol || value_type == Type::kBool)) {
        d_.error(c.node.location,
                 "sum adds numbers, and this is " + std::string(type_name(value_type)),
                 c.node.length);
        ok = false;
      } else if (value_type == Type::kBool) {
        d_.error(c.node.location,
                 c.op + " orders numbers or symbols, and this is " + type_name(value_type),
                 c.node.length);
        ok = false;
      }
    }
  }
  Type result_type = Type::kNumber;
  if (a.op == engine::Aggregate::Op::kMin || a.op == engine::Aggregate::Op::kMax) {
    result_type = value_type;
  }
  if (a.op == engine::Aggregate::Op::kArgMin || a.op == engine::Aggregate::Op::kArgMax) {
    auto w = inner.find(c.witness.name);
    if (w == inner.end() || !w->second.bound) {
      unbound(c.witness, ("as the choice of " + c.op).c_str());
      ok = false;
    } else {
      result_type = w->second.type;
    }
    a.witness = c.witness.name;
  }
  in_aggregate_ = false;
  if (inner.count(c.variable) > 0) {
    d_.error(c.variable_location,
             "?" + c.variable + " is the result of " + c.op + ", so it cannot be used inside it",
             c.variable.size() + 1);
    ok = false;
  }
  scope[c.variable].type = result_type;
  if (!ok) return std::nullopt;
  return engine::Literal::aggregated(c.variable, std::move(a));
}

std::optional<engine::Pattern> Compiler::negated(const Node& call, const Pred& p, Scope& scope) {
  bool ok = true;
  for (const Node& a : call.args) {
    if (a.kind != Node::Kind::kVariable) continue;
    auto it = scope.find(a.name);
    if (it == scope.end() || !it->second.bound) {
      d_.error(
          a.location,
          "unbound variable '?" + a.name + "' in a 'not': " +
              (in_aggregate_ ? "no pattern of the aggregate gives it a value (an aggregate's "
                               "conditions bind every variable they use)"
                             : "only patterns give variables values; write _ for 'anything here'"),
          a.length);
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return pattern(call, p, scope, false);
}

std::optional<engine::Rule> Compiler::compile_rule(const RuleDef& r,
                                                   const std::optional<Node>& head) {
  bool ok = head.has_value();
  records_.clear();
  failed_reads_.clear();
  group_uses_.clear();
  std::vector<Item> items = conditions(r.when, ok);
  std::set<std::string> added;
  attribute_reads(items, added);
  Scope scope;
  engine::Rule out;
  out.name = r.name;
  out.location = r.location;
  if (!body(items, scope, out.body)) ok = false;
  if (head) {
    for (const Node& a : head->args) {
      // With no conditions at all (reported by the reader) every variable is unbound.
      if (r.when.empty()) break;
      if (a.kind == Node::Kind::kVariable && (scope.count(a.name) == 0 || !scope[a.name].bound)) {
        unbound(a, "in 'then:'");
        ok = false;
      }
    }
    const Pred& p = preds_.at(head->name);
    if (ok) {
      auto h = pattern(*head, p, scope, false, true);
      if (!h) {
        ok = false;
      } else {
        out.head = std::move(*h);
      }
    }
    for (const Item& item : items) {
      // An aggregate reads its conditions' predicates as a negation does: all of them,
      // final, before its rule's head.
      for (const Item& part : item.inner) {
        if (part.predicate == nullptr) continue;
        edges_.push_back({head->name, part.predicate->name, true, item.condition.location,
                          item.condition.length, item.condition.op});
      }
      if (item.predicate == nullptr) continue;
      edges_.push_back({head->name, item.predicate->name,
                        item.condition.kind == Condition::Kind::kNegated, item.condition.location,
                        item.condition.node.length + 4, "not"});
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

// A negated edge inside a strongly connected component of the predicate graph is recursion
// through negation. Reported once per component, at a negated condition on the cycle.
void Compiler::check_negation_cycles() {
  std::map<std::string, std::vector<const Edge*>> out;  // head -> edges to what it reads
  for (const Edge& e : edges_) out[e.head].push_back(&e);
  std::set<std::string> reported;
  for (const Edge& e : edges_) {
    if (!e.negated || reported.count(e.head) > 0) continue;
    // Is there a path from e.body back to e.head?
    std::vector<std::string> path = find_path(out, e.body, e.head);
    if (path.empty()) continue;
    const bool negation = e.via == "not";
    std::string cycle = e.head + " -> " + (negation ? "not " + e.body : e.via + "(" + e.body + ")");
    for (std::size_t i = 1; i < path.size(); ++i) cycle += " -> " + path[i];
    d_.error(
        e.location,
        std::string("recursion through ") + (negation ? "negation: " : "an aggregate: ") + cycle,
        e.length);
    d_.note(negation ? "a rule may not depend, directly or through other rules, on the absence "
                       "of what it derives"
                     : "a rule may not aggregate over what it derives, directly or through "
                       "other rules: the result would change what it is computed from");
    for (const std::string& p : path) reported.insert(p);
    reported.insert(e.head);
  }
}

std::vector<std::string> Compiler::find_path(
    const std::map<std::string, std::vector<const Edge*>>& out, const std::string& from,
    const std::string& to) {
  std::map<std::string, std::string> parent;
  std::vector<std::string> queue{from};
  parent[from] = from;
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const std::string n = queue[i];
    if (n == to) {
      std::vector<std::string> path{to};
      for (std::string c = to; c != from;) {
        c = parent[c];
        path.push_back(c);
      }
      std::reverse(path.begin(), path.end());
      return path;
    }
    auto it = out.find(n);
    if (it == out.end()) continue;
    for (const Edge* e : it->second) {
      if (parent.emplace(e->body, n).second) queue.push_back(e->body);
    }
  }
  return {};
}

void compile_program(const MergedProgram& program, const engine::Builtins& builtins,
                     Diagnostics& diagnostics, std::vector<engine::Rule>& rules,
                     std::vector<engine::UpdateRule>& updates, std::vector<Param>& params,
                     std::vector<PredicateInfo>& predicates) {
  Compiler(program, builtins, diagnostics).run(rules, updates, params, predicates);
}

}  // namespace scenekb::rules::internal
