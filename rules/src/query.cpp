#include "scenekb/rules/query.h"

#include <map>

#include "syntax.h"

namespace scenekb::rules {

namespace {

using internal::Node;

// The call `text` is, checked against the engine's vocabulary: a known predicate with its
// number of arguments, each a value or (unless `values_only`) a variable or `_`.
Node checked_call(std::string_view text, const engine::Engine& e, const RuleSet* rules,
                  const std::string& name, bool values_only) {
  const std::string whole(text);
  const auto fail = [&](engine::SourceLocation at, std::string message, std::size_t length) {
    Diagnostic d;
    d.location = std::move(at);
    d.message = std::move(message);
    d.length = length;
    throw QueryError(std::move(d), whole);
  };
  internal::Text t{whole, {name, 1, 1}, true, {}};
  std::vector<internal::SyntaxError> errors;
  std::optional<Node> call = internal::parse_pattern(t, errors);
  if (!call) {
    const internal::SyntaxError& x = errors.front();
    fail(x.location, x.message, x.length);
  }
  const std::optional<engine::PredicateId> id = e.find_predicate(call->name);
  if (!id) {
    // Every predicate the rules know, whether or not some fact of it holds now.
    std::vector<std::string> names;
    if (rules != nullptr)
      for (const PredicateInfo& p : rules->predicates()) names.push_back(p.name);
    fail(call->location,
         "unknown predicate '" + brief(call->name) + "'" + suggestion(call->name, names),
         call->name.size());
  }
  if (const PredicateInfo* info = rules != nullptr ? rules->find_predicate(call->name) : nullptr;
      info != nullptr && info->role == PredicateInfo::Role::kEvent && values_only) {
    fail(call->location,
         "'" + call->name +
             "' is an event: it holds only while it is fired, so there is no fact of "
             "it to ask about",
         call->name.size());
  }
  if (e.arity(*id) != static_cast<int>(call->args.size())) {
    fail(call->location,
         "'" + call->name + "' takes " + std::to_string(e.arity(*id)) + " arguments, not " +
             std::to_string(call->args.size()),
         call->name.size());
  }
  for (const Node& n : call->args) {
    const bool value = n.kind == Node::Kind::kInt || n.kind == Node::Kind::kFloat ||
                       n.kind == Node::Kind::kSymbol || n.kind == Node::Kind::kString;
    const bool pattern = n.kind == Node::Kind::kVariable || n.kind == Node::Kind::kWildcard;
    if (value || (pattern && !values_only)) continue;
    fail(n.location,
         "'" + brief(internal::to_text(n)) + "' is not " +
             (values_only ? "a value: give a ground atom such as on(b3, b2)"
                          : "a value, a variable or _: a query is a pattern such as on(?x, b1)"),
         n.length);
  }
  return *call;
}

}  // namespace

QueryError::QueryError(Diagnostic diagnostic, std::string text)
    : std::runtime_error(diagnostic.location.to_string() + ": " + diagnostic.message),
      diagnostic_(std::move(diagnostic)),
      text_(std::move(text)) {}

std::string QueryError::formatted() const {
  SourceTexts sources;
  sources.add(diagnostic_.location.file, text_);
  Diagnostics all;
  all.add(diagnostic_);
  return format(all, sources);
}

Query Query::parse(std::string_view text, const engine::Engine& engine, const RuleSet* rules,
                   const std::string& name) {
  const Node call = checked_call(text, engine, rules, name, false);
  Query q;
  q.predicate_ = call.name;
  for (const Node& n : call.args) {
    Arg a;
    switch (n.kind) {
      case Node::Kind::kWildcard:
        a.kind = Arg::Kind::kWildcard;
        break;
      case Node::Kind::kVariable:
        a.kind = Arg::Kind::kVariable;
        a.name = n.name;
        break;
      case Node::Kind::kInt:
        a.kind = Arg::Kind::kInt;
        a.int_value = n.int_value;
        break;
      case Node::Kind::kFloat:
        a.kind = Arg::Kind::kFloat;
        a.float_value = n.float_value;
        break;
      default:  // a symbol, bare or quoted
        a.kind = Arg::Kind::kSymbol;
        a.name = n.name;
        break;
    }
    q.args_.push_back(std::move(a));
  }
  return q;
}

bool Query::matches(const engine::Engine& e, engine::AtomView atom) const {
  if (atom.args.size() != args_.size() || e.predicate_name(atom.predicate) != predicate_)
    return false;
  std::map<std::string, engine::Term> bound;
  for (std::size_t i = 0; i < args_.size(); ++i) {
    const Arg& a = args_[i];
    const engine::Term& t = atom.args[i];
    switch (a.kind) {
      case Arg::Kind::kWildcard:
        break;
      case Arg::Kind::kVariable: {
        auto [it, fresh] = bound.emplace(a.name, t);
        if (!fresh && !(it->second == t)) return false;
        break;
      }
      case Arg::Kind::kInt:  // 1 matches 1 and 1.0, as == does in rules
        if (t.is_int() ? t.as_int() != a.int_value
                       : !t.is_float() || t.as_float() != static_cast<double>(a.int_value))
          return false;
        break;
      case Arg::Kind::kFloat:
        if (!t.is_number() || t.to_double() != a.float_value) return false;
        break;
      case Arg::Kind::kSymbol:
        if (!t.is_symbol() || e.symbols().name(t.as_symbol()) != a.name) return false;
        break;
    }
  }
  return true;
}

std::vector<engine::FactId> Query::facts(const engine::Engine& engine) const {
  std::vector<engine::FactId> out;
  const std::optional<engine::PredicateId> p = engine.find_predicate(predicate_);
  if (!p) return out;
  for (engine::FactId f : engine.facts(*p))
    if (matches(engine, engine.atom(f))) out.push_back(f);
  return out;
}

engine::Atom parse_ground_atom(std::string_view text, engine::Engine& engine, const RuleSet* rules,
                               const std::string& name) {
  const Node call = checked_call(text, engine, rules, name, true);
  engine::Atom out;
  out.predicate = *engine.find_predicate(call.name);
  for (const Node& n : call.args) {
    if (n.kind == Node::Kind::kInt) {
      out.args.push_back(engine::Term::integer(n.int_value));
    } else if (n.kind == Node::Kind::kFloat) {
      out.args.push_back(engine::Term::real(n.float_value));
    } else {
      out.args.push_back(engine.symbol(n.name));
    }
  }
  return out;
}

void check_ground_atom(std::string_view text, const engine::Engine& engine, const RuleSet* rules,
                       const std::string& name) {
  (void)checked_call(text, engine, rules, name, true);
}

}  // namespace scenekb::rules
