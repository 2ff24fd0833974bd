// The public facade: argument checking and translation to the internal operations.
#include "scenekb/engine/engine.h"

#include <algorithm>
#include <stdexcept>

#include "atom_parser.h"
#include "engine_impl.h"
#include "store_inline.h"

namespace scenekb::engine {

using internal::EngineImpl;
using internal::Label;

namespace internal {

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
  PredicateId id(static_cast<PredicateId::Underlying>(predicates_.size()));
  PredicateData data;
  data.name = key;
  data.arity = arity;
  predicates_.push_back(std::move(data));
  predicate_ids_.emplace(std::move(key), id);
  return id;
}

std::optional<PredicateId> EngineImpl::find_predicate(std::string_view name) const {
  auto it = predicate_ids_.find(std::string(name));
  if (it == predicate_ids_.end()) return std::nullopt;
  return it->second;
}

void EngineImpl::check_atom(const Atom& atom) const {
  if (!atom.predicate.valid() || atom.predicate.value() >= predicates_.size()) {
    throw EngineError("atom with an unknown predicate id");
  }
  const PredicateData& p = pred(atom.predicate);
  if (static_cast<int>(atom.args.size()) != p.arity) {
    throw ArityError("predicate '" + p.name + "' has " + std::to_string(p.arity) +
                     " argument(s), got " + std::to_string(atom.args.size()));
  }
  for (const Term& t : atom.args) {
    if (t.is_symbol() && t.as_symbol().value() >= symbols_.size()) {
      throw EngineError("atom of '" + p.name + "' has a symbol that this engine did not intern");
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

Batch& Batch::assert_fact(Atom atom, Provenance provenance) {
  ops_.push_back({true, std::move(atom), std::move(provenance)});
  return *this;
}

Batch& Batch::retract_fact(Atom atom) {
  ops_.push_back({false, std::move(atom), {}});
  return *this;
}

Engine::Engine() : Engine(EngineOptions{}) {}
Engine::Engine(EngineOptions options) : impl_(std::make_unique<EngineImpl>(options)) {
  impl_->ensure_strata(0);
}
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

SymbolTable& Engine::symbols() { return impl_->symbols_; }
const SymbolTable& Engine::symbols() const { return impl_->symbols_; }
Term Engine::symbol(std::string_view name) { return Term::symbol(impl_->symbols_.intern(name)); }

PredicateId Engine::predicate(std::string_view name, int arity) {
  const std::size_t known = impl_->predicates_.size();
  PredicateId p = impl_->predicate(name, arity);
  if (impl_->predicates_.size() != known) impl_->stratify();  // give it a stratum
  return p;
}

std::optional<PredicateId> Engine::find_predicate(std::string_view name) const {
  return impl_->find_predicate(name);
}

const std::string& Engine::predicate_name(PredicateId p) const { return impl_->pred(p).name; }
int Engine::arity(PredicateId p) const { return impl_->pred(p).arity; }

void Engine::declare_functional(std::string_view name, int arity, int key_arity) {
  if (key_arity < 0 || key_arity >= arity) {
    throw std::invalid_argument("functional key of '" + std::string(name) +
                                "' must have between 0 and arity-1 arguments");
  }
  PredicateId p = predicate(name, arity);
  internal::PredicateData& data = impl_->pred(p);
  if (data.functional_key == key_arity) return;
  std::uint32_t mask = key_arity == 0 ? 0 : (key_arity >= 32 ? ~0U : ((1U << key_arity) - 1));
  data.functional_key = key_arity;
  data.functional_index = mask == 0 ? -1 : impl_->ensure_index(p, mask);
}

Builtins& Engine::builtins() { return impl_->builtins_; }

Engine::RuleAdded Engine::add_rule(const Rule& rule) {
  RuleAdded result;
  result.id = impl_->add_rule(rule, result.changes);
  return result;
}

ChangeSet Engine::remove_rule(RuleId rule) { return impl_->remove_rule(rule); }

std::optional<RuleId> Engine::find_rule(std::string_view name) const {
  for (const internal::CompiledRule& r : impl_->rules()) {
    if (r.alive && !r.auxiliary && r.source.name == name) return r.id;
  }
  return std::nullopt;
}

const Rule& Engine::rule(RuleId rule) const { return impl_->rules().at(rule.value()).source; }

std::vector<RuleId> Engine::rules() const {
  std::vector<RuleId> out;
  for (const internal::CompiledRule& r : impl_->rules()) {
    if (r.alive && !r.auxiliary) out.push_back(r.id);
  }
  return out;
}

int Engine::stratum(PredicateId p) const { return impl_->pred(p).stratum; }

UpdateRuleId Engine::add_update_rule(const UpdateRule& rule) {
  UpdateRuleId id = impl_->add_update_rule(rule);
  impl_->stratify();
  return id;
}

void Engine::remove_update_rule(UpdateRuleId rule) {
  auto& updates = impl_->updates();
  if (rule.value() >= updates.size() || !updates[rule.value()].alive) {
    throw RuleError("no such update rule");
  }
  updates[rule.value()].alive = false;
}

const UpdateRule& Engine::update_rule(UpdateRuleId rule) const {
  return impl_->updates().at(rule.value()).source;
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
  for (const Batch::Op& op : batch.ops()) impl_->check_atom(op.atom);
  EngineImpl& e = *impl_;
  e.begin_operation();
  std::vector<FactId>& functional_in_batch = e.scratch_functional_;  // reused: no allocation
  functional_in_batch.clear();
  for (const Batch::Op& op : batch.ops()) {
    if (!op.assert_it) {
      if (auto f = e.find(op.atom.predicate, op.atom.args)) {
        e.set_premise(*f, false);
        e.provenance_.erase(*f);
      }
      continue;
    }
    const FactId f = e.find_or_create(op.atom.predicate, op.atom.args);
    const internal::PredicateData& p = e.pred(op.atom.predicate);
    if (p.functional_key >= 0) {
      // Replace the premise with the same key, if any.
      const auto key = static_cast<std::size_t>(p.functional_key);
      const std::vector<FactId>* same_key = &p.in_facts;
      if (p.functional_index >= 0) {
        const auto index = static_cast<std::size_t>(p.functional_index);
        same_key = e.bucket(op.atom.predicate, p.functional_index,
                            EngineImpl::index_key(op.atom.args, p.indexes[index].mask));
      }
      // set_premise creates no facts, so the bucket stays as it is while we walk it.
      // Premises asserted earlier in this batch are not IN (so not listed) yet.
      auto replace = [&](FactId g) {
        if (g == f || !e.node(g).premise) return;
        std::span<const Term> ga = e.args(g);
        if (std::equal(ga.begin(), ga.begin() + static_cast<long>(key), op.atom.args.begin())) {
          e.set_premise(g, false);
          e.provenance_.erase(g);
        }
      };
      for (std::size_t i = 0; same_key != nullptr && i < same_key->size(); ++i) {
        replace((*same_key)[i]);
      }
      for (FactId g : functional_in_batch) replace(g);
      functional_in_batch.push_back(f);
    }
    e.set_premise(f, true);
    if (!op.provenance.source.empty() || op.provenance.time) {
      e.provenance_[f] = op.provenance;
    } else {
      e.provenance_.erase(f);
    }
  }
  e.propagate();
  return e.finish_operation();
}

std::optional<FactId> Engine::find(const Atom& atom) const {
  if (!atom.predicate.valid() || atom.predicate.value() >= impl_->predicates_.size() ||
      static_cast<int>(atom.args.size()) != impl_->pred(atom.predicate).arity) {
    return std::nullopt;
  }
  return impl_->find(atom.predicate, atom.args);
}

bool Engine::holds(const Atom& atom) const {
  auto f = find(atom);
  return f && impl_->node(*f).label == Label::kIn;
}

bool Engine::is_in(FactId fact) const {
  return fact.valid() && fact.value() < impl_->nodes_size() && impl_->node(fact).alive &&
         impl_->node(fact).label == Label::kIn;
}

bool Engine::is_premise(FactId fact) const {
  return fact.valid() && fact.value() < impl_->nodes_size() && impl_->node(fact).premise;
}

AtomView Engine::atom(FactId fact) const {
  if (!fact.valid() || fact.value() >= impl_->nodes_size() || !impl_->node(fact).alive) {
    throw EngineError("fact id " + std::to_string(fact.value()) + " is not live");
  }
  return {impl_->node(fact).predicate, impl_->args(fact)};
}

std::vector<FactId> Engine::facts() const {
  std::vector<FactId> out;
  for (std::size_t p = 0; p < impl_->predicates_.size(); ++p) {
    auto more = facts(PredicateId(static_cast<PredicateId::Underlying>(p)));
    out.insert(out.end(), more.begin(), more.end());
  }
  return out;
}

std::vector<FactId> Engine::facts(PredicateId predicate) const {
  std::vector<FactId> out = impl_->pred(predicate).in_facts;
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t Engine::fact_count() const {
  std::size_t n = 0;
  for (const internal::PredicateData& p : impl_->predicates_) n += p.in_facts.size();
  return n;
}

std::vector<JustificationId> Engine::justifications(FactId fact) const {
  return impl_->node(fact).justifications;
}

JustificationInfo Engine::justification(JustificationId id) const {
  const internal::Justification& j = impl_->just(id);
  JustificationInfo info;
  info.rule = j.rule;
  info.head = j.head;
  const auto in = impl_->in_list(j);
  const auto out = impl_->out_list(j);
  info.in.assign(in.begin(), in.end());
  info.out.assign(out.begin(), out.end());
  info.valid = impl_->justification_valid(id);
  const internal::CompiledRule& rule = impl_->rules()[j.rule.value()];
  const auto values = impl_->bindings(j);
  for (std::size_t i = 0; i < values.size() && i < rule.slots.names.size(); ++i) {
    info.bindings.emplace_back(rule.slots.names[i], format_term(values[i], impl_->symbols_));
  }
  return info;
}

std::vector<Solution> Engine::query(const std::vector<Literal>& conditions) const {
  internal::SlotMap slots;
  std::vector<Term> constants;
  auto& e = const_cast<EngineImpl&>(*impl_);  // NOLINT: compiling may intern constants
  internal::Plan plan = e.compile_query(conditions, slots, constants);
  std::vector<Term> values(slots.names.size());
  std::vector<Solution> out;
  impl_->match_query(plan, constants, values, [&](const std::vector<Term>& v) {
    Solution s;
    for (std::size_t i = 0; i < slots.names.size(); ++i) s.emplace(slots.names[i], v[i]);
    out.push_back(std::move(s));
  });
  return out;
}

const RuleStats& Engine::stats(RuleId rule) const { return impl_->rules().at(rule.value()).stats; }

const std::vector<RuntimeIssue>& Engine::runtime_issues() const { return impl_->runtime_issues_; }

std::uint64_t Engine::runtime_issues_dropped() const { return impl_->runtime_issues_dropped_; }

Atom Engine::parse_atom(std::string_view text) {
  internal::ParsedAtom parsed = internal::parse_atom(text, impl_->symbols_);
  return {predicate(parsed.predicate, static_cast<int>(parsed.args.size())),
          std::move(parsed.args)};
}

std::string Engine::format(const Atom& atom) const {
  return impl_->format(atom.predicate, atom.args);
}

std::string Engine::format(AtomView atom) const { return impl_->format(atom.predicate, atom.args); }

}  // namespace scenekb::engine
