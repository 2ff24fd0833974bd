// EngineImpl's vocabulary (predicates by name and arity), the checks every call makes of an
// atom from outside, and the runtime issues rules report: what the facade (engine.cpp) and
// the internals share.
#include <cmath>
#include <string>

#include "engine_impl.h"
#include "scenekb/engine/syntax.h"

namespace scenekb::engine {

namespace internal {

ArityError arity_mismatch(const PredicateData& p, std::size_t given) {
  return ArityError("predicate '" + p.name + "' has " + std::to_string(p.arity) +
                    " argument(s), got " + std::to_string(given));
}

PredicateId EngineImpl::predicate(std::string_view name, int arity) {
  if (name.empty()) throw EngineError("a predicate needs a name");
  if (arity < 0) throw ArityError("negative arity for predicate '" + std::string(name) + "'");
  std::string key(name);
  if (auto it = predicate_ids_.find(key); it != predicate_ids_.end()) {
    const PredicateData& p = pred(it->second);
    if (p.arity != arity) {
      throw ArityError("predicate '" + key + "' has " + std::to_string(p.arity) +
                       " argument(s), used here with " + std::to_string(arity));
    }
    return it->second;
  }
  if (arity > Engine::kMaxArity) {
    throw ArityError("predicate '" + key + "' would have " + std::to_string(arity) +
                     " arguments; at most " + std::to_string(Engine::kMaxArity) + " are supported");
  }
  PredicateId id(static_cast<PredicateId::Underlying>(predicates_.size()));
  PredicateData data;
  data.name = key;
  data.arity = arity;
  data.internal = is_reserved_name(key);
  data.replan_above = options_.replan_min_facts;
  drifted_.reserve(predicates_.size() + 1);  // so that noting a drift never allocates
  predicates_.push_back(std::move(data));
  try {
    predicate_ids_.emplace(std::move(key), id);
  } catch (...) {
    predicates_.pop_back();
    throw;
  }
  return id;
}

std::optional<PredicateId> EngineImpl::find_predicate(std::string_view name) const {
  auto it = predicate_ids_.find(std::string(name));
  if (it == predicate_ids_.end() || pred(it->second).internal) return std::nullopt;
  return it->second;
}

const PredicateData& EngineImpl::known_pred(PredicateId p) const {
  if (!p.valid() || p.value() >= predicates_.size()) {
    throw InvalidIdError("no predicate has id " + std::to_string(p.value()) + " in this engine");
  }
  return predicates_[p.value()];
}

void EngineImpl::check_atom(const Atom& atom) const {
  const PredicateData& p = known_pred(atom.predicate);
  if (p.internal) {
    throw InvalidIdError("'" + p.name + "' is one of the engine's own predicates");
  }
  if (static_cast<int>(atom.args.size()) != p.arity) throw arity_mismatch(p, atom.args.size());
  for (const Term& t : atom.args) {
    if (t.is_symbol() && t.as_symbol().value() >= symbols_.size()) {
      throw InvalidIdError("atom of '" + p.name + "' has a symbol that this engine did not intern");
    }
    if (t.is_float() && !std::isfinite(t.as_float())) {
      throw EngineError("atom of '" + p.name + "' has a number that is not finite (" +
                        format_term(t, symbols_) + ")");
    }
  }
}

std::string EngineImpl::format(PredicateId predicate, std::span<const Term> args) const {
  std::string s = pred(predicate).name;
  if (args.empty()) return s;
  s += '(';
  for (std::size_t i = 0; i < args.size(); ++i) {
    s += (i ? ", " : "") + format_term(args[i], symbols_);
  }
  return s + ')';
}

void EngineImpl::record_runtime_issue(const CompiledRule& rule, std::uint32_t literal,
                                      std::string message) {
  const Literal& l = rule.source.body[literal];
  const CompiledRule& shown = rule.auxiliary ? rules_[rule.parent.value()] : rule;
  record_issue({shown.source.name, l.location.known() ? l.location : shown.source.location,
                l.expr.to_string() + ": " + std::move(message)});
}

void EngineImpl::record_issue(RuntimeIssue issue) {
  if (runtime_issues_.size() >= options_.runtime_issue_limit) {
    ++runtime_issues_dropped_;
    return;
  }
  runtime_issues_.push_back(std::move(issue));
}

}  // namespace internal

}  // namespace scenekb::engine
