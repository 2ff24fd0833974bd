// The compiler's values, patterns and expressions, and their types.
#include "compiler.h"

namespace scenekb::rules::internal {

Constant Compiler::constant(const ParamValue& v) {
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

const ParamDef* Compiler::param(const Node& n) {
  auto it = params_.find(n.name);
  if (it == params_.end()) {
    std::vector<std::string> names;
    names.reserve(params_.size());
    for (const auto& [name, p] : params_) names.push_back(name);
    d_.error(n.location, "unknown parameter '$" + n.name + "'" + suggestion(n.name, names),
             n.length);
    return nullptr;
  }
  return it->second;
}

Type Compiler::param_type(const ParamDef& p) {
  return p.value.kind == ParamValue::Kind::kSymbol ? Type::kSymbol : Type::kNumber;
}

// Resolves a call node as a pattern of a known predicate; reports and returns null if it is
// not one.
const Pred* Compiler::pattern_predicate(Node& call, bool create) {
  auto it = preds_.find(call.name);
  if (it == preds_.end()) {
    std::vector<std::string> names = predicate_names();
    d_.error(call.location, "unknown predicate '" + call.name + "'" + suggestion(call.name, names),
             call.name.size());
    d_.note("declare it under 'predicates:' (facts given from outside) or derive it with a rule");
    return nullptr;
  }
  const Pred& p = it->second;
  if (!expand_pattern(call, p, create)) return nullptr;
  return &p;
}

// Converts one argument of a pattern. `binding`: a positive pattern or trigger, whose
// variables it binds; otherwise its variables must be bound already.
std::optional<PatternArg> Compiler::pattern_arg(const Node& a, Type declared, Scope& scope,
                                                bool binding, bool head) {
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
    case Node::Kind::kField:
      if (auto v = field_variable(a)) return pattern_arg(*v, declared, scope, binding, head);
      return std::nullopt;
    case Node::Kind::kCall:
      break;
  }
  d_.error(a.location,
           "a pattern's argument is a ?variable, a value, a $parameter or _; compute '" +
               to_text(a) + "' with 'let ?name = ...' first",
           a.length);
  return std::nullopt;
}

bool Compiler::check_constant(const Node& a, Type actual, Type declared) {
  if (declared == Type::kAny || declared == actual) return true;
  d_.error(a.location,
           "type error: '" + to_text(a) + "' is " + type_name(actual) + ", but this argument is " +
               type_name(declared),
           a.length);
  return false;
}

std::optional<engine::Pattern> Compiler::pattern(const Node& call, const Pred& p, Scope& scope,
                                                 bool binding, bool head) {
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

// Converts and type-checks an expression; every variable in it must be bound in `scope`.
std::optional<Expr> Compiler::expression(const Node& n, Scope& scope, Type& type) {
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
      if (auto r = record_value(n)) {
        d_.error(n.location,
                 "?" + n.name + " is a " + r->type->name +
                     ": pass it to a function that takes one, or read one of its fields "
                     "(?" +
                     n.name + "." + r->type->fields.front().name + ")",
                 n.length);
        return std::nullopt;
      }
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
    case Node::Kind::kField: {
      lowered_ = true;
      auto v = field_variable(n);
      if (!v) return std::nullopt;
      return expression(*v, scope, type);
    }
    case Node::Kind::kCall:
      break;
  }
  if (is_attribute_read(n)) {
    lowered_ = true;
    return attribute_value(n, scope, type);
  }
  return call(n, scope, type);
}

Expr Compiler::located(Expr e, const Node& n) {
  e.location = n.location;
  return e;
}

void Compiler::unbound(const Node& var, const char* where) {
  d_.error(var.location,
           "unbound variable '?" + var.name + "' " + where +
               (in_aggregate_ ? ": no pattern of the aggregate gives it a value (an aggregate's "
                                "conditions bind every variable they use)"
                              : ": no pattern of the 'when:' gives it a value"),
           var.length);
}

std::optional<Expr> Compiler::call(const Node& n, Scope& scope, Type& type) {
  const engine::Builtins::Entry* entry = function(n.name);
  if (entry == nullptr) {
    if (n.name == "count" || n.name == "sum" || n.name == "argmin" || n.name == "argmax") {
      // Its conditions are not expressions: checking them as such would only add noise.
      d_.error(n.location,
               "an aggregate is the whole value of a 'let' in a rule's 'when:', e.g. "
               "let ?n = " +
                   n.name + "(...); compute with its result in another condition",
               n.name.size());
      return std::nullopt;
    }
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
  const bool core = builtins_.is_core(n.name);
  // A record argument (a point, a box) is its slots, in order.
  std::vector<Node> flat;
  for (const Node& a : n.args) {
    if (!a.label.empty()) {
      d_.error(a.label_location,
               "a function's arguments are given in order, not by name ('" + a.label + "=')",
               a.label.size());
      return std::nullopt;
    }
    if (auto r = core ? std::nullopt : record_value(a)) {
      lowered_ = true;
      slot_variables(*r, a, flat);
    } else {
      flat.push_back(a);
    }
  }
  const auto count = static_cast<int>(flat.size());
  const bool hypot = n.name == "hypot";
  if ((hypot && count != 2 && count != 3) || (!hypot && builtins_.find(n.name, count) == nullptr)) {
    std::string arities;
    for (const engine::Builtins::Entry* f : builtins_.forms(n.name)) {
      arities += (arities.empty() ? "" : " or ") + std::to_string(f->arity);
    }
    d_.error(n.location,
             "'" + n.name + "' takes " + (hypot ? std::string("2 or 3") : arities) + " argument" +
                 (arities == "1" ? "" : "s") + ", not " + std::to_string(count) +
                 (count == static_cast<int>(n.args.size())
                      ? std::string()
                      : " (its records spread into " + std::to_string(count) + " numbers)"),
             n.length);
    if (!core) d_.note("its forms: scenekb builtins " + n.name);
    return std::nullopt;
  }
  std::vector<Expr> args;
  bool ok = true;
  std::vector<Type> types;
  for (const Node& a : flat) {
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
  type = Type::kAny;
  if (core && is_order(n.name) && types.size() == 2 &&
      (types[0] == Type::kSymbol || types[1] == Type::kSymbol)) {
    // Symbols are ordered by spelling (tie-breaking); a symbol and a number have no order.
    for (std::size_t i = 0; i < 2; ++i) {
      if (types[i] == Type::kNumber || types[i] == Type::kBool) {
        d_.error(n.location,
                 "type error: '" + to_text(n) + "' orders a symbol and " + type_name(types[i]) +
                     ": symbols are ordered only among themselves",
                 n.length);
        ok = false;
      }
    }
    type = Type::kBool;
  } else if (core && (is_arithmetic(n.name) || is_order(n.name))) {
    for (std::size_t i = 0; i < types.size(); ++i) {
      if (types[i] == Type::kSymbol || types[i] == Type::kBool) {
        d_.error(flat[i].location,
                 "type error: '" + n.name + "' needs numbers, but '" + to_text(flat[i]) + "' is " +
                     type_name(types[i]),
                 flat[i].length);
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
        d_.error(flat[i].location,
                 "type error: '" + n.name + "' needs true/false, but '" + to_text(flat[i]) +
                     "' is a symbol",
                 flat[i].length);
        ok = false;
      }
    }
    type = Type::kBool;
  }
  if (!ok) return std::nullopt;
  return located(Expr::call(n.name, std::move(args)), n);
}

// An attribute read (`confidence(?o)`, `pose(?a).at`): its pattern was added to the
// conditions (attribute_reads); here it is the variable that pattern binds.
std::optional<Expr> Compiler::attribute_value(const Node& n, Scope& scope, Type& type) {
  const std::string name = to_text(n);
  if (failed_reads_.count(name) > 0) return std::nullopt;
  auto it = records_.find(name);
  if (it == records_.end()) {
    d_.error(n.location,
             "'" + n.name +
                 "(...)' reads an attribute, which only a rule's or update's "
                 "conditions and actions can do (not a 'then:', a trigger or a key)",
             n.name.size());
    return std::nullopt;
  }
  if (it->second.type != nullptr) {
    d_.error(n.location,
             "'" + name + "' is a " + it->second.type->name +
                 ": pass it to a function that takes one, or read one of its fields (" + name +
                 "." + it->second.type->fields.front().name + ")",
             n.length);
    return std::nullopt;
  }
  Node v;
  v.kind = Node::Kind::kVariable;
  v.name = name;
  v.location = n.location;
  v.length = n.length;
  return expression(v, scope, type);
}

std::string Compiler::written_text(const Node& n) {
  if (n.kind == Node::Kind::kParam) {
    if (auto it = params_.find(n.name); it != params_.end()) {
      return constant(it->second->value).to_text();
    }
  }
  Node copy = n;
  std::vector<Node*> stack{&copy};
  while (!stack.empty()) {
    Node* x = stack.back();
    stack.pop_back();
    if (x->kind == Node::Kind::kParam) {
      if (auto it = params_.find(x->name); it != params_.end()) {
        const Constant c = constant(it->second->value);
        x->kind = c.is_symbol() ? Node::Kind::kSymbol
                  : c.is_int()  ? Node::Kind::kInt
                                : Node::Kind::kFloat;
        if (c.is_symbol()) x->name = c.symbol_name();
        if (c.is_int()) x->int_value = c.int_value();
        if (c.is_float()) x->float_value = c.float_value();
      }
      continue;
    }
    for (Node& a : x->args) stack.push_back(&a);
  }
  return to_text(copy);
}

// A test must say true or false: `abs(?z)` alone is a number, almost always a forgotten
// comparison.
std::optional<Expr> Compiler::test(const Node& n, Scope& scope) {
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
}  // namespace scenekb::rules::internal
