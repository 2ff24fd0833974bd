// Checking a merged rule program and compiling it to engine rules. Every check reports and
// goes on, so one run lists every problem: unknown names, arities, unbound variables, types,
// unused parameters, recursion through negation.
#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <set>

#include "merged.h"

namespace scenekb::rules::internal {

namespace {

using engine::Constant;
using engine::Expr;
using engine::PatternArg;

enum class Type { kAny, kNumber, kSymbol, kBool };

const char* type_name(Type t) {
  switch (t) {
    case Type::kNumber:
      return "a number";
    case Type::kSymbol:
      return "a symbol";
    case Type::kBool:
      return "true/false";
    case Type::kAny:
      break;
  }
  return "a value";
}

Type of(ArgType a) {
  switch (a) {
    case ArgType::kNumber:
      return Type::kNumber;
    case ArgType::kSymbol:
      return Type::kSymbol;
    case ArgType::kAny:
      break;
  }
  return Type::kAny;
}

bool is_arithmetic(const std::string& f) {
  static const std::set<std::string> k = {"+",   "-",    "*",     "/",    "neg", "abs",  "min",
                                          "max", "sqrt", "floor", "ceil", "pow", "hypot"};
  return k.count(f) > 0;
}
bool is_order(const std::string& f) { return f == "<" || f == "<=" || f == ">" || f == ">="; }
bool is_equality(const std::string& f) { return f == "==" || f == "!="; }
bool is_logic(const std::string& f) { return f == "and" || f == "or" || f == "not"; }

struct Pred {
  std::string name;
  int arity = 0;
  PredicateInfo::Role role = PredicateInfo::Role::kPremise;
  int key = -1;
  std::vector<ArgType> types;  // declared ones; empty for derived
  SourceLocation location;
};

struct VarInfo {
  Type type = Type::kAny;
  bool bound = false;
  SourceLocation first_use;
};

// One rule's or update's variables.
using Scope = std::map<std::string, VarInfo>;

class Compiler {
 public:
  Compiler(const MergedProgram& m, const engine::Builtins& b, Diagnostics& d)
      : m_(m), builtins_(b), d_(d) {}

  void run(std::vector<engine::Rule>& rules, std::vector<engine::UpdateRule>& updates,
           std::vector<Param>& params, std::vector<PredicateInfo>& predicates) {
    for (const ParamDef& p : m_.params) params_[p.name] = &p;
    mark_referenced_params();
    declare_predicates();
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
      predicates.push_back({p.name, p.arity, p.role, p.key, p.location});
    }
  }

 private:
  // A parameter written anywhere counts as used, even in an item that fails to compile: the
  // warning is about parameters nothing refers to.
  void mark_referenced_params() {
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
    for (const UpdateDef& u : m_.updates) {
      for (const Text& t : u.when) scan(t);
      for (const Text& t : u.actions) scan(t);
      if (u.on) scan(*u.on);
    }
  }

  // --- Vocabulary ---------------------------------------------------------------------------

  std::vector<std::string> predicate_names() const {
    std::vector<std::string> out;
    for (const auto& [name, p] : preds_) out.push_back(name);
    return out;
  }

  void declare_predicates() {
    for (const PredicateDecl& decl : m_.predicates) {
      if (builtins_.find(decl.name) != nullptr) {
        d_.error(decl.location,
                 "'" + decl.name + "' is the name of a built-in function; choose another name",
                 decl.name.size());
        continue;
      }
      Pred p;
      p.name = decl.name;
      p.arity = static_cast<int>(decl.args.size());
      p.role = decl.event ? PredicateInfo::Role::kEvent : PredicateInfo::Role::kPremise;
      p.key = decl.key;
      p.types = decl.args;
      p.location = decl.location;
      preds_[p.name] = std::move(p);
    }
  }

  // Heads first: a rule may use a predicate that a later rule derives.
  void parse_heads() {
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
        if (builtins_.find(h.name) != nullptr) {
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
                 "'" + h.name + "' is an event: rules derive facts, events only trigger updates",
                 h.name.size());
        heads_[i].reset();
      } else if (p.arity != arity) {
        arity_error(h, p);
        heads_[i].reset();
      } else if (p.role == PredicateInfo::Role::kPremise && p.key >= 0) {
        d_.error(h.location,
                 "'" + h.name + "' is functional (one value per key) and cannot be derived",
                 h.name.size());
        heads_[i].reset();
      }
    }
  }

  void arity_error(const Node& call, const Pred& p) {
    d_.error(call.location,
             "'" + p.name + "' takes " + std::to_string(p.arity) + " argument" +
                 (p.arity == 1 ? "" : "s") + ", not " + std::to_string(call.args.size()),
             call.length);
    d_.note("'" + p.name + "' is " +
            (p.role == PredicateInfo::Role::kDerived ? "derived at " : "declared at ") +
            p.location.to_string());
  }

  void report(const std::vector<SyntaxError>& errors) {
    for (const SyntaxError& e : errors) d_.error(e.location, e.message, e.length);
  }

  // --- Values -------------------------------------------------------------------------------

  static Constant constant(const ParamValue& v) {
    switch (v.kind) {
      case ParamValue::Kind::kInt:
        return {v.int_value};
      case ParamValue::Kind::kFloat:
        return {v.float_value};
      case ParamValue::Kind::kSymbol:
        break;
    }
    return Constant::symbol(v.symbol);
  }

  const ParamDef* param(const Node& n) {
    auto it = params_.find(n.name);
    if (it == params_.end()) {
      std::vector<std::string> names;
      for (const auto& [name, p] : params_) names.push_back(name);
      d_.error(n.location, "unknown parameter '$" + n.name + "'" + suggestion(n.name, names),
               n.length);
      return nullptr;
    }
    return it->second;
  }

  static Type param_type(const ParamDef& p) {
    return p.value.kind == ParamValue::Kind::kSymbol ? Type::kSymbol : Type::kNumber;
  }

  // --- Patterns -----------------------------------------------------------------------------

  // Resolves a call node as a pattern of a known predicate; reports and returns null if it is
  // not one.
  const Pred* pattern_predicate(const Node& call, const char* role) {
    auto it = preds_.find(call.name);
    if (it == preds_.end()) {
      std::vector<std::string> names = predicate_names();
      d_.error(call.location,
               "unknown predicate '" + call.name + "'" + suggestion(call.name, names),
               call.name.size());
      d_.note("declare it under 'predicates:' (facts given from outside) or derive it with a rule");
      return nullptr;
    }
    const Pred& p = it->second;
    if (static_cast<int>(call.args.size()) != p.arity) {
      arity_error(call, p);
      return nullptr;
    }
    (void)role;
    return &p;
  }

  // Converts one argument of a pattern. `binding`: a positive pattern or trigger, whose
  // variables it binds; otherwise its variables must be bound already.
  std::optional<PatternArg> pattern_arg(const Node& a, Type declared, Scope& scope, bool binding,
                                        bool head) {
    switch (a.kind) {
      case Node::Kind::kVariable: {
        VarInfo& v = scope[a.name];
        if (!v.first_use.known()) v.first_use = a.location;
        if (binding) {
          v.bound = true;
          if (v.type == Type::kAny) v.type = declared;
        }
        return engine::var(a.name);
      }
      case Node::Kind::kWildcard:
        if (head) {
          d_.error(a.location,
                   "'_' (anything) cannot appear in a 'then:': a derived fact names "
                   "every argument");
          return std::nullopt;
        }
        return engine::any();
      case Node::Kind::kInt:
        if (!check_constant(a, Type::kNumber, declared)) return std::nullopt;
        return PatternArg(Constant(a.int_value));
      case Node::Kind::kFloat:
        if (!check_constant(a, Type::kNumber, declared)) return std::nullopt;
        return PatternArg(Constant(a.float_value));
      case Node::Kind::kSymbol:
      case Node::Kind::kString:
        if (!check_constant(a, Type::kSymbol, declared)) return std::nullopt;
        return PatternArg(Constant::symbol(a.name));
      case Node::Kind::kParam: {
        const ParamDef* p = param(a);
        if (p == nullptr) return std::nullopt;
        if (!check_constant(a, param_type(*p), declared)) return std::nullopt;
        return PatternArg(constant(p->value));
      }
      case Node::Kind::kCall:
        break;
    }
    d_.error(a.location,
             "a pattern's argument is a ?variable, a value, a $parameter or _; compute '" +
                 to_text(a) + "' with 'let ?name = ...' first",
             a.length);
    return std::nullopt;
  }

  bool check_constant(const Node& a, Type actual, Type declared) {
    if (declared == Type::kAny || declared == actual) return true;
    d_.error(a.location,
             "type error: '" + to_text(a) + "' is " + type_name(actual) +
                 ", but this argument is " + type_name(declared),
             a.length);
    return false;
  }

  std::optional<engine::Pattern> pattern(const Node& call, const Pred& p, Scope& scope,
                                         bool binding, bool head = false) {
    engine::Pattern out;
    out.predicate = call.name;
    out.location = call.location;
    bool ok = true;
    for (std::size_t i = 0; i < call.args.size(); ++i) {
      const Type declared = i < p.types.size() ? of(p.types[i]) : Type::kAny;
      auto arg = pattern_arg(call.args[i], declared, scope, binding, head);
      if (arg) {
        out.args.push_back(std::move(*arg));
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return out;
  }

  // --- Expressions --------------------------------------------------------------------------

  // Converts and type-checks an expression; every variable in it must be bound in `scope`.
  std::optional<Expr> expression(const Node& n, Scope& scope, Type& type) {
    switch (n.kind) {
      case Node::Kind::kInt:
        type = Type::kNumber;
        return located(Expr(Constant(n.int_value)), n);
      case Node::Kind::kFloat:
        type = Type::kNumber;
        return located(Expr(Constant(n.float_value)), n);
      case Node::Kind::kSymbol:
      case Node::Kind::kString:
        type = Type::kSymbol;
        return located(Expr::constant(Constant::symbol(n.name)), n);
      case Node::Kind::kParam: {
        const ParamDef* p = param(n);
        if (p == nullptr) return std::nullopt;
        type = param_type(*p);
        return located(Expr::constant(constant(p->value)), n);
      }
      case Node::Kind::kVariable: {
        auto it = scope.find(n.name);
        if (it == scope.end() || !it->second.bound) {
          unbound(n, context_);
          return std::nullopt;
        }
        type = it->second.type;
        return located(ev(n.name), n);
      }
      case Node::Kind::kWildcard:
        d_.error(n.location,
                 "'_' (anything) only stands for a pattern's argument, not a value in a test");
        return std::nullopt;
      case Node::Kind::kCall:
        break;
    }
    return call(n, scope, type);
  }

  static Expr ev(const std::string& name) { return Expr::variable(name); }

  static Expr located(Expr e, const Node& n) {
    e.location = n.location;
    return e;
  }

  void unbound(const Node& var, const char* where) {
    d_.error(var.location,
             "unbound variable '?" + var.name + "' " + where +
                 ": no pattern of the 'when:' gives it a value",
             var.length);
  }

  std::optional<Expr> call(const Node& n, Scope& scope, Type& type) {
    const engine::Builtins::Entry* entry = builtins_.find(n.name);
    if (entry == nullptr) {
      if (preds_.count(n.name) > 0) {
        d_.error(n.location,
                 "'" + n.name +
                     "' is a predicate, not a function: a pattern stands alone as a "
                     "'when:' item",
                 n.name.size());
      } else {
        std::vector<std::string> names = builtins_.names();
        d_.error(n.location, "unknown function '" + n.name + "'" + suggestion(n.name, names),
                 n.name.size());
      }
      // Still check the arguments, for their own problems.
      for (const Node& a : n.args) {
        Type ignored = Type::kAny;
        expression(a, scope, ignored);
      }
      return std::nullopt;
    }
    const auto count = static_cast<int>(n.args.size());
    const bool hypot = n.name == "hypot";
    if ((hypot && count != 2 && count != 3) ||
        (!hypot && entry->arity >= 0 && entry->arity != count)) {
      d_.error(n.location,
               "'" + n.name + "' takes " +
                   (hypot ? std::string("2 or 3") : std::to_string(entry->arity)) + " argument" +
                   (entry->arity == 1 ? "" : "s") + ", not " + std::to_string(count),
               n.length);
      return std::nullopt;
    }
    std::vector<Expr> args;
    bool ok = true;
    std::vector<Type> types;
    for (const Node& a : n.args) {
      Type t = Type::kAny;
      auto e = expression(a, scope, t);
      if (!e) {
        ok = false;
        continue;
      }
      args.push_back(std::move(*e));
      types.push_back(t);
    }
    if (!ok) return std::nullopt;
    const bool core = builtins_.is_core(n.name);
    type = Type::kAny;
    if (core && (is_arithmetic(n.name) || is_order(n.name))) {
      for (std::size_t i = 0; i < types.size(); ++i) {
        if (types[i] == Type::kSymbol || types[i] == Type::kBool) {
          d_.error(n.args[i].location,
                   "type error: '" + n.name + "' needs numbers, but '" + to_text(n.args[i]) +
                       "' is " + type_name(types[i]),
                   n.args[i].length);
          ok = false;
        }
      }
      type = is_order(n.name) ? Type::kBool : Type::kNumber;
    } else if (core && is_equality(n.name)) {
      if (types.size() == 2 && types[0] != Type::kAny && types[1] != Type::kAny &&
          (types[0] == Type::kSymbol) != (types[1] == Type::kSymbol)) {
        d_.error(n.location,
                 "type error: '" + to_text(n) + "' compares " + type_name(types[0]) + " with " +
                     type_name(types[1]) + ": it is always " + (n.name == "==" ? "false" : "true"),
                 n.length);
        ok = false;
      }
      type = Type::kBool;
    } else if (core && is_logic(n.name)) {
      for (std::size_t i = 0; i < types.size(); ++i) {
        if (types[i] == Type::kSymbol) {
          d_.error(n.args[i].location,
                   "type error: '" + n.name + "' needs true/false, but '" + to_text(n.args[i]) +
                       "' is a symbol",
                   n.args[i].length);
          ok = false;
        }
      }
      type = Type::kBool;
    }
    if (!ok) return std::nullopt;
    return located(Expr::call(n.name, std::move(args)), n);
  }

  // A test must say true or false: `abs(?z)` alone is a number, almost always a forgotten
  // comparison.
  std::optional<Expr> test(const Node& n, Scope& scope) {
    Type t = Type::kAny;
    auto e = expression(n, scope, t);
    if (e && (t == Type::kNumber || t == Type::kSymbol)) {
      d_.error(n.location,
               "type error: a test must be true or false, but '" + to_text(n) + "' is " +
                   type_name(t) + "; compare it, e.g. '" + to_text(n) + " < 0.05'",
               n.length);
      return std::nullopt;
    }
    return e;
  }

  // --- Rules --------------------------------------------------------------------------------

  struct Item {
    Condition condition;
    const Pred* predicate = nullptr;  // for patterns
  };

  // Parses and classifies `when:` items. A call alone is a pattern when its name is a
  // predicate, a test when it is a function.
  std::vector<Item> conditions(const std::vector<Text>& when, bool& ok) {
    std::vector<Item> out;
    for (const Text& t : when) {
      std::vector<SyntaxError> errors;
      auto c = parse_condition(t, errors);
      report(errors);
      if (!c) {
        ok = false;
        continue;
      }
      Item item{std::move(*c), nullptr};
      Condition& cond = item.condition;
      const bool lone_call = cond.node.kind == Node::Kind::kCall && !cond.node.infix &&
                             cond.node.name != "not" && cond.node.name != "neg";
      if (cond.kind == Condition::Kind::kTest && lone_call &&
          builtins_.find(cond.node.name) == nullptr) {
        cond.kind = Condition::Kind::kPattern;
      }
      if (cond.kind == Condition::Kind::kNegated && builtins_.find(cond.node.name) != nullptr) {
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
        item.predicate = pattern_predicate(cond.node, "when");
        if (item.predicate == nullptr) {
          ok = false;
          // Its variables count as bound, so one unknown name is one error, not one per use.
          if (cond.kind == Condition::Kind::kPattern) unknown_patterns_.push_back(cond.node);
          continue;
        }
        if (item.predicate->role == PredicateInfo::Role::kEvent) {
          d_.error(cond.node.location,
                   "'" + cond.node.name +
                       "' is an event: it triggers updates ('on:') and is "
                       "never a fact to match",
                   cond.node.name.size());
          ok = false;
          continue;
        }
      }
      out.push_back(std::move(item));
    }
    return out;
  }

  // Binds the variables of positive patterns and lets, then converts every item.
  bool body(std::vector<Item>& items, Scope& scope, std::vector<engine::Literal>& out) {
    bool ok = unknown_patterns_.empty();
    for (const Node& call : unknown_patterns_) {
      for (const Node& a : call.args) {
        if (a.kind == Node::Kind::kVariable) scope[a.name].bound = true;
      }
    }
    unknown_patterns_.clear();
    std::vector<std::optional<engine::Pattern>> positives(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].condition.kind != Condition::Kind::kPattern) continue;
      positives[i] = pattern(items[i].condition.node, *items[i].predicate, scope, true);
      if (!positives[i]) ok = false;
    }
    // Lets bind in order of dependency; a let may use another let's variable.
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].condition.kind == Condition::Kind::kLet) {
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
          engine::Literal l = engine::Literal::positive(std::move(*positives[i]));
          l.location = c.location;
          out.push_back(std::move(l));
          break;
        }
        case Condition::Kind::kNegated: {
          auto p = negated(c.node, *items[i].predicate, scope);
          if (!p) {
            ok = false;
            break;
          }
          engine::Literal l = engine::Literal::negated(std::move(*p));
          l.location = c.location;
          out.push_back(std::move(l));
          break;
        }
        case Condition::Kind::kTest: {
          context_ = "in a test";
          auto e = test(c.node, scope);
          if (!e) {
            ok = false;
            break;
          }
          engine::Literal l = engine::Literal::test(std::move(*e));
          l.location = c.location;
          out.push_back(std::move(l));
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
          engine::Literal l = engine::Literal::assign(c.variable, std::move(*e));
          l.location = c.location;
          out.push_back(std::move(l));
          break;
        }
      }
    }
    return ok;
  }

  std::optional<engine::Pattern> negated(const Node& call, const Pred& p, Scope& scope) {
    bool ok = true;
    for (const Node& a : call.args) {
      if (a.kind != Node::Kind::kVariable) continue;
      auto it = scope.find(a.name);
      if (it == scope.end() || !it->second.bound) {
        d_.error(a.location,
                 "unbound variable '?" + a.name +
                     "' in a 'not': only patterns give variables values; write _ for "
                     "'anything here'",
                 a.length);
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return pattern(call, p, scope, false);
  }

  std::optional<engine::Rule> compile_rule(const RuleDef& r, const std::optional<Node>& head) {
    bool ok = head.has_value();
    std::vector<Item> items = conditions(r.when, ok);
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
        if (item.predicate == nullptr) continue;
        edges_.push_back({head->name, item.predicate->name,
                          item.condition.kind == Condition::Kind::kNegated, item.condition.location,
                          item.condition.node.length + 4});
      }
    }
    if (!ok) return std::nullopt;
    return out;
  }

  // --- Updates ------------------------------------------------------------------------------

  std::optional<engine::UpdateRule> compile_update(const UpdateDef& u) {
    bool ok = true;
    engine::UpdateRule out;
    out.name = u.name;
    out.location = u.location;
    Scope scope;
    if (u.on) {
      std::vector<SyntaxError> errors;
      auto trigger = parse_pattern(*u.on, errors);
      report(errors);
      const Pred* p = trigger ? pattern_predicate(*trigger, "on") : nullptr;
      if (p != nullptr && p->role != PredicateInfo::Role::kEvent) {
        d_.error(trigger->location,
                 "'" + trigger->name +
                     "' is not an event; declare it under 'events:' to trigger "
                     "updates with it",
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
    std::vector<Item> items = conditions(u.when, ok);
    if (!body(items, scope, out.conditions)) ok = false;
    if (!actions(u, scope, out)) ok = false;
    if (!ok) return std::nullopt;
    return out;
  }

  // Attribute changes (`confidence(?o) += 5`, `clamp confidence(?o) between 0 and 100`) on the
  // same attribute and key chain into one value: read once, changed in order, asserted once.
  struct Attribute {
    std::string key_text;  // e.g. "confidence(?o)"
    const Pred* predicate = nullptr;
    std::vector<std::optional<Expr>> keys;
    std::optional<Expr> value;  // the value so far; empty: the current value, not read yet
    std::string current;        // the variable holding the current value, once read
    SourceLocation location;
  };

  bool actions(const UpdateDef& u, Scope& scope, engine::UpdateRule& out) {
    bool ok = true;
    context_ = "in an action";
    std::vector<Attribute> attributes;
    for (const Text& t : u.actions) {
      std::vector<SyntaxError> errors;
      auto a = parse_action(t, errors);
      report(errors);
      if (!a) {
        ok = false;
        continue;
      }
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
      out.actions.push_back(std::move(action));
    }
    return ok;
  }

  const Pred* premise_predicate(const Node& target, const char* verb) {
    const Pred* p = pattern_predicate(target, verb);
    if (p == nullptr) return nullptr;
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

  bool fact_action(const ActionSyntax& a, Scope& scope, engine::UpdateRule& out) {
    const bool create = a.kind == ActionSyntax::Kind::kCreate;
    const Pred* p = premise_predicate(a.target, create ? "create" : "forget");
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

  bool attribute_action(const ActionSyntax& a, Scope& scope, std::vector<Attribute>& attributes,
                        engine::UpdateRule& out) {
    const Node& target = a.target;
    auto it = preds_.find(target.name);
    if (it == preds_.end()) {
      d_.error(
          target.location,
          "unknown attribute '" + target.name + "'" + suggestion(target.name, predicate_names()),
          target.name.size());
      return false;
    }
    const Pred& p = it->second;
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
        d_.error(n.location,
                 "type error: '" + to_text(n) + "' is " + type_name(t) + ", not a number",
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

  // --- Strata -------------------------------------------------------------------------------

  struct Edge {
    std::string head;
    std::string body;
    bool negated;
    SourceLocation location;
    std::size_t length;  // of the condition, for the caret
  };

  // A negated edge inside a strongly connected component of the predicate graph is recursion
  // through negation. Reported once per component, at a negated condition on the cycle.
  void check_negation_cycles() {
    std::map<std::string, std::vector<const Edge*>> out;  // head -> edges to what it reads
    for (const Edge& e : edges_) out[e.head].push_back(&e);
    std::set<std::string> reported;
    for (const Edge& e : edges_) {
      if (!e.negated || reported.count(e.head) > 0) continue;
      // Is there a path from e.body back to e.head?
      std::vector<std::string> path = find_path(out, e.body, e.head);
      if (path.empty()) continue;
      std::string cycle = e.head + " -> not " + e.body;
      for (std::size_t i = 1; i < path.size(); ++i) cycle += " -> " + path[i];
      d_.error(e.location, "recursion through negation: " + cycle, e.length);
      d_.note(
          "a rule may not depend, directly or through other rules, on the absence of what it "
          "derives");
      for (const std::string& p : path) reported.insert(p);
      reported.insert(e.head);
    }
  }

  static std::vector<std::string> find_path(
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

  const MergedProgram& m_;
  const engine::Builtins& builtins_;
  Diagnostics& d_;
  std::map<std::string, const ParamDef*> params_;
  std::set<std::string> used_params_;
  std::map<std::string, Pred> preds_;
  std::vector<std::optional<Node>> heads_;
  std::vector<Edge> edges_;
  std::vector<Node> unknown_patterns_;  // of the conditions being compiled
  const char* context_ = "in a test";   // where expressions being converted are, for messages
};

}  // namespace

void compile_program(const MergedProgram& program, const engine::Builtins& builtins,
                     Diagnostics& diagnostics, std::vector<engine::Rule>& rules,
                     std::vector<engine::UpdateRule>& updates, std::vector<Param>& params,
                     std::vector<PredicateInfo>& predicates) {
  Compiler(program, builtins, diagnostics).run(rules, updates, params, predicates);
}

}  // namespace scenekb::rules::internal
