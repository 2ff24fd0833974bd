// The public facade: argument checking and translation to the internal operations.
//
// Error policy (engine.h): every call checks its arguments before changing anything and
// throws a subclass of EngineError for bad ones; an id this engine did not issue, or that
// names nothing any more, is an InvalidIdError. Mutating calls then run atomically(): if
// anything throws during the change (a limit, memory, a user function), the engine is put
// back as it was and the exception goes on.
#include "scenekb/engine/engine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "atom_parser.h"
#include "atomically.h"
#include "engine_impl.h"
#include "program.h"
#include "scenekb/engine/syntax.h"
#include "store_inline.h"

namespace scenekb::engine {

using internal::EngineImpl;
using internal::Label;

Batch& Batch::assert_fact(Atom atom, Provenance provenance) {
  ops_.push_back({true, std::move(atom), std::move(provenance)});
  return *this;
}

Batch& Batch::retract_fact(Atom atom) {
  ops_.push_back({false, std::move(atom), {}});
  return *this;
}

OptionProblems EngineOptions::validate() const {
  OptionProblems p;
  const auto at_least_one = [&](std::size_t value, const char* field) {
    if (value < 1) p.push_back({field, "must be at least 1"});
  };
  at_least_one(max_facts, "max_facts");
  at_least_one(max_justifications, "max_justifications");
  at_least_one(explain_depth, "explain_depth");
  at_least_one(explain_width, "explain_width");
  at_least_one(explain_lines, "explain_lines");
  at_least_one(why_not_budget, "why_not_budget");
  if (history_length > kMaxHistoryLength)
    p.push_back({"history_length", "must be at most " + std::to_string(kMaxHistoryLength) +
                                       ", not " + std::to_string(history_length)});
  if (!clock.empty() && !is_predicate_name(clock))
    p.push_back({"clock", "must be empty or a predicate name: " + predicate_name_problem(clock)});
  return p;
}

Engine::Engine() : Engine(EngineOptions{}) {}
Engine::Engine(EngineOptions options) {
  // Like every error the engine throws, an EngineError (engine.h), listing every problem.
  if (OptionProblems problems = options.validate(); !problems.empty())
    throw EngineError(InvalidOptions("EngineOptions", std::move(problems)).what());
  impl_ = std::make_unique<EngineImpl>(std::move(options));
  impl_->ensure_strata(0);
}
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

EngineImpl& Engine::impl() const {
  if (!impl_) throw EngineError("this Engine was moved from; it holds nothing");
  if (internal::builtin_call_depth > 0)
    throw EngineError(
        "an engine was called from inside a built-in function, in the middle of an operation: "
        "built-ins must be pure functions of their arguments (builtins.h)");
  impl_->check_usable();
  return *impl_;
}

SymbolTable& Engine::symbols() { return impl().symbols_; }
const SymbolTable& Engine::symbols() const { return impl().symbols_; }
Term Engine::symbol(std::string_view name) { return Term::symbol(impl().symbols_.intern(name)); }

PredicateId Engine::predicate(std::string_view name, int arity) {
  EngineImpl& e = impl();
  if (const std::string problem = predicate_name_problem(name); !problem.empty()) {
    throw EngineError(problem);
  }
  // A new predicate is in no rule, so its stratum is 0 and nothing needs restratifying.
  return e.predicate(name, arity);
}

std::optional<PredicateId> Engine::find_predicate(std::string_view name) const {
  return impl().find_predicate(name);
}

const std::string& Engine::predicate_name(PredicateId p) const { return impl().known_pred(p).name; }
int Engine::arity(PredicateId p) const { return impl().known_pred(p).arity; }

void Engine::declare_functional(std::string_view name, int arity, int key_arity) {
  EngineImpl& e = impl();
  if (key_arity < 0 || key_arity >= arity) {
    throw std::invalid_argument("functional key of '" + std::string(name) +
                                "' must have between 0 and arity-1 arguments");
  }
  PredicateId p = predicate(name, arity);
  internal::PredicateData& data = e.pred(p);
  if (data.functional_key == key_arity) return;
  // key_arity < arity <= kMaxArity = 64, so the shift is in range.
  const std::uint64_t mask = (std::uint64_t{1} << key_arity) - 1;
  const int index = mask == 0 ? -1 : e.ensure_index(p, mask);  // strong guarantee
  data.functional_key = key_arity;
  data.functional_index = index;
}

Builtins& Engine::builtins() { return impl().builtins_; }

Engine::RuleAdded Engine::add_rule(const Rule& rule) {
  RulesAdded added = add_rules(std::span<const Rule>(&rule, 1));
  return {added.ids.front(), std::move(added.changes)};
}

Engine::RulesAdded Engine::add_rules(std::span<const Rule> rules) {
  RulesAdded result;
  impl().refuse_in_what_if("add_rules");
  result.ids = impl().add_rules(rules, result.changes);
  return result;
}

ChangeSet Engine::remove_rule(RuleId rule) {
  impl().refuse_in_what_if("remove_rule");
  return impl().remove_rule(rule);
}

std::optional<RuleId> Engine::find_rule(std::string_view name) const {
  const EngineImpl& e = impl();
  auto it = e.rule_names_.find(std::string(name));
  if (it == e.rule_names_.end()) return std::nullopt;
  return it->second;
}

namespace {

const internal::CompiledRule& user_rule(const EngineImpl& e, RuleId rule) {
  if (!rule.valid() || rule.value() >= e.rules().size() || !e.rules()[rule.value()].alive ||
      e.rules()[rule.value()].auxiliary) {
    throw InvalidIdError("no rule has id " + std::to_string(rule.value()) + " in this engine");
  }
  return e.rules()[rule.value()];
}

const internal::CompiledUpdate& user_update(const EngineImpl& e, UpdateRuleId rule) {
  if (!rule.valid() || rule.value() >= e.updates().size() || !e.updates()[rule.value()].alive) {
    throw InvalidIdError("no update rule has id " + std::to_string(rule.value()) +
                         " in this engine");
  }
  return e.updates()[rule.value()];
}

const internal::Node& live_node(const EngineImpl& e, FactId fact) {
  if (!fact.valid() || fact.value() >= e.nodes_size() || !e.node(fact).alive) {
    throw InvalidIdError("fact id " + std::to_string(fact.value()) + " is not live");
  }
  return e.node(fact);
}

}  // namespace

const Rule& Engine::rule(RuleId rule) const { return user_rule(impl(), rule).source; }

std::vector<RuleId> Engine::rules() const {
  std::vector<RuleId> out;
  for (const internal::CompiledRule& r : impl().rules()) {
    if (r.alive && !r.auxiliary) out.push_back(r.id);
  }
  return out;
}

int Engine::stratum(PredicateId p) const { return impl().known_pred(p).stratum; }

UpdateRuleId Engine::add_update_rule(const UpdateRule& rule) {
  impl().refuse_in_what_if("add_update_rule");
  return impl().add_update_rule(rule);
}

void Engine::remove_update_rule(UpdateRuleId rule) {
  EngineImpl& e = impl();
  e.refuse_in_what_if("remove_update_rule");
  user_update(e, rule);
  e.updates()[rule.value()].alive = false;
}

const UpdateRule& Engine::update_rule(UpdateRuleId rule) const {
  return user_update(impl(), rule).source;
}

ChangeSet Engine::assert_fact(const Atom& atom, Provenance provenance) {
  Batch b;
  b.assert_fact(atom, std::move(provenance));
  return apply(b);
}

ChangeSet Engine::retract_fact(const Atom& atom) {
  Batch b;
  b.retract_fact(atom);
  return apply(b);
}

ChangeSet Engine::apply(const Batch& batch) {
  EngineImpl& e = impl();
  for (const Batch::Op& op : batch.ops()) {
    e.check_atom(op.atom);
    if (op.assert_it) e.check_premise_predicate(op.atom.predicate);
  }
  for (const Batch::Op& op : batch.ops()) e.claim_symbols(op.atom.args);
  e.premise_undo_.clear();
  return e.atomically([&] { return e.apply_batch(batch); }, [&] { e.undo_premises(); });
}

std::optional<FactId> Engine::find(const Atom& atom) const {
  const EngineImpl& e = impl();
  if (!atom.predicate.valid() || atom.predicate.value() >= e.predicates_.size() ||
      e.pred(atom.predicate).internal ||
      static_cast<int>(atom.args.size()) != e.pred(atom.predicate).arity) {
    return std::nullopt;
  }
  return e.find(atom.predicate, atom.args);
}

bool Engine::holds(const Atom& atom) const {
  auto f = find(atom);
  return f && impl().node(*f).label == Label::kIn;
}

bool Engine::is_in(FactId fact) const {
  const EngineImpl& e = impl();
  return fact.valid() && fact.value() < e.nodes_size() && e.node(fact).alive &&
         e.node(fact).label == Label::kIn;
}

bool Engine::is_premise(FactId fact) const {
  const EngineImpl& e = impl();
  return fact.valid() && fact.value() < e.nodes_size() && e.node(fact).alive &&
         e.node(fact).premise;
}

AtomView Engine::atom(FactId fact) const {
  const EngineImpl& e = impl();
  const internal::Node& n = live_node(e, fact);
  return {n.predicate, e.args(fact)};
}

std::vector<FactId> Engine::facts() const {
  const EngineImpl& e = impl();
  std::vector<FactId> out;
  for (const internal::PredicateData& p : e.predicates_) {
    if (p.internal) continue;
    out.insert(out.end(), p.in_facts.begin(), p.in_facts.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<FactId> Engine::facts(PredicateId predicate) const {
  std::vector<FactId> out = impl().known_pred(predicate).in_facts;
  std::sort(out.begin(), out.end());
  return out;
}

Engine::Holdings Engine::holdings() const {
  const EngineImpl& e = impl();
  Holdings h;
  h.facts = fact_count();
  h.stored_facts = e.live_nodes();
  h.justifications = e.live_justifications_;
  h.symbols = e.symbols_.size();
  h.history_symbols = e.history_.symbols();
  h.history_records = e.history_.records();
  return h;
}

std::size_t Engine::fact_count() const {
  std::size_t n = 0;
  for (const internal::PredicateData& p : impl().predicates_) {
    if (!p.internal) n += p.in_facts.size();
  }
  return n;
}

std::vector<JustificationId> Engine::justifications(FactId fact) const {
  return live_node(impl(), fact).justifications;
}

JustificationInfo Engine::justification(JustificationId id) const {
  const EngineImpl& e = impl();
  if (!id.valid() || id.value() >= e.justification_slots() || !e.just(id).alive) {
    throw InvalidIdError("justification id " + std::to_string(id.value()) + " is not live");
  }
  const internal::Justification& j = e.just(id);
  JustificationInfo info;
  info.rule = j.rule;
  info.head = j.head;
  const auto in = e.in_list(j);
  const auto out = e.out_list(j);
  info.in.assign(in.begin(), in.end());
  info.out.assign(out.begin(), out.end());
  info.valid = e.justification_valid(id);
  const internal::CompiledRule& rule = e.rules()[j.rule.value()];
  const auto values = e.bindings(j);
  for (std::size_t i = 0; i < values.size() && i < rule.slots.names.size(); ++i) {
    info.bindings.emplace_back(rule.slots.names[i], format_term(values[i], e.symbols_));
  }
  return info;
}

std::vector<Solution> Engine::query(const std::vector<Literal>& conditions) const {
  internal::SlotMap slots;
  std::vector<Term> constants;
  auto& e = const_cast<EngineImpl&>(impl());  // NOLINT: compiling may intern constants
  internal::Plan plan = e.compile_query(conditions, slots, constants);
  std::vector<Term> values(slots.names.size());
  std::vector<Solution> out;
  e.match_query(plan, constants, values, [&](const std::vector<Term>& v) {
    Solution s;
    for (std::size_t i = 0; i < slots.names.size(); ++i) s.emplace(slots.names[i], v[i]);
    out.push_back(std::move(s));
  });
  return out;
}

const RuleStats& Engine::stats(RuleId rule) const { return user_rule(impl(), rule).stats; }

const std::vector<RuntimeIssue>& Engine::runtime_issues() const { return impl().runtime_issues_; }

std::uint64_t Engine::runtime_issues_dropped() const { return impl().runtime_issues_dropped_; }

Atom Engine::parse_atom(std::string_view text) {
  internal::ParsedAtom parsed = internal::parse_atom(text, impl().symbols_);
  return {predicate(parsed.predicate, static_cast<int>(parsed.args.size())),
          std::move(parsed.args)};
}

std::optional<Atom> Engine::find_atom(std::string_view text) const {
  const EngineImpl& e = impl();
  // Looked up, not interned (and not against a copy of the table: that would cost the KB).
  bool unknown_symbol = false;
  internal::ParsedAtom parsed = internal::parse_known_atom(text, e.symbols_, unknown_symbol);
  if (unknown_symbol) return std::nullopt;
  const std::optional<PredicateId> p = find_predicate(parsed.predicate);
  if (!p) return std::nullopt;
  if (static_cast<int>(parsed.args.size()) != e.pred(*p).arity)
    throw internal::arity_mismatch(e.pred(*p), parsed.args.size());
  return Atom{*p, std::move(parsed.args)};
}

std::string Engine::format(const Atom& atom) const {
  return format(AtomView{atom.predicate, atom.args});
}

std::string Engine::format(AtomView atom) const {
  const EngineImpl& e = impl();
  const internal::PredicateData& p = e.known_pred(atom.predicate);
  if (static_cast<int>(atom.args.size()) != p.arity)
    throw internal::arity_mismatch(p, atom.args.size());
  for (const Term& t : atom.args) {
    if (t.is_symbol() && t.as_symbol().value() >= e.symbols_.size()) {
      throw InvalidIdError("atom of '" + p.name + "' has a symbol that this engine did not intern");
    }
  }
  return e.format(atom.predicate, atom.args);
}

}  // namespace scenekb::engine
