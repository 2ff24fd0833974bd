// Applying a batch of premise changes: premise flags in order, functional replacement, one
// propagation, provenance swapped in only once everything else has succeeded.
#include <algorithm>

#include "engine_impl.h"
#include "store_inline.h"

namespace scenekb::engine::internal {

namespace {

// Above this many functional premises in one batch, finding one with the same key goes
// through a hash multimap instead of a walk of the list.
constexpr std::size_t kLinearBatchKeys = 16;

std::uint64_t key_hash(PredicateId predicate, std::span<const Term> args, int key) {
  return hash_atom(predicate, args.first(static_cast<std::size_t>(key)));
}

}  // namespace

void EngineImpl::check_premise_predicate(PredicateId predicate) const {
  const PredicateData& p = pred(predicate);
  if (p.deriving_rules > 0) {
    std::string rule;
    for (const CompiledRule& r : rules_) {
      if (r.alive && r.head == predicate) {
        rule = r.auxiliary ? rules_[r.parent.value()].source.name : r.source.name;
        break;
      }
    }
    throw EngineError("'" + p.name + "' is derived by rule '" + rule +
                      "': a derived predicate has no premises (assert what it is derived from)");
  }
}

void EngineImpl::change_premise(FactId f, bool premise) {
  Node& n = node(f);
  if (n.premise == premise) return;
  premise_undo_.emplace_back(f, n.premise);
  set_premise(f, premise);
}

void EngineImpl::replace_same_key(FactId f, const PredicateData& p) {
  const std::span<const Term> a = args(f);
  const PredicateId predicate = node(f).predicate;
  const auto key = static_cast<std::size_t>(p.functional_key);
  auto same_key = [&](FactId g) {
    if (g == f || node(g).predicate != predicate || !node(g).premise) return false;
    const std::span<const Term> b = args(g);
    return std::equal(b.begin(), b.begin() + static_cast<long>(key), a.begin());
  };
  // Premises of this key that are IN. change_premise creates no facts, so the bucket stays as
  // it is while it is walked.
  const std::vector<FactId>* bucket = &p.in_facts;
  if (p.functional_index >= 0) {
    const auto index = static_cast<std::size_t>(p.functional_index);
    bucket = this->bucket(predicate, p.functional_index, index_key(a, p.indexes[index].mask));
  }
  for (std::size_t i = 0; bucket != nullptr && i < bucket->size(); ++i) {
    if (same_key((*bucket)[i])) change_premise((*bucket)[i], false);
  }
  // Premises asserted earlier in this batch: not IN (so not listed) yet.
  if (batch_functional_.size() < kLinearBatchKeys) {
    for (FactId g : batch_functional_) {
      if (same_key(g)) change_premise(g, false);
    }
    batch_functional_.push_back(f);
    if (batch_functional_.size() == kLinearBatchKeys) {
      for (FactId g : batch_functional_) {
        const PredicateData& gp = pred(node(g).predicate);
        batch_functional_index_.emplace(key_hash(node(g).predicate, args(g), gp.functional_key), g);
      }
    }
    return;
  }
  const std::uint64_t h = key_hash(predicate, a, p.functional_key);
  auto [begin, end] = batch_functional_index_.equal_range(h);
  for (auto it = begin; it != end; ++it) {
    if (same_key(it->second)) change_premise(it->second, false);
  }
  batch_functional_index_.emplace(h, f);
}

ChangeSet EngineImpl::apply_batch(const Batch& batch) {
  begin_operation();
  std::size_t provenance_count = stage_batch(batch);
  propagate();
  ChangeSet changes = finish_operation();
  std::vector<std::shared_ptr<const UpdateMatch>> matches;
  add_change_updates(changes, provenance_count, now_, matches);
  commit(provenance_count, matches);
  return changes;
}

void EngineImpl::add_change_updates(ChangeSet& changes, std::size_t& staged,
                                    std::optional<double> time,
                                    std::vector<std::shared_ptr<const UpdateMatch>>& matches) {
  const ChangeSet step = run_change_updates(changes, staged, time, matches);
  if (!step.empty()) changes = ChangeSet::compose(changes, step);
}

void EngineImpl::commit(std::size_t provenance_count,
                        const std::vector<std::shared_ptr<const UpdateMatch>>& matches) {
  // A what-if's matches are not history: the history stays as it was (its premises still
  // carry their matches as provenance, for explaining inside the what-if).
  if (what_if_) {
    commit_provenance(provenance_count);
    return;
  }
  history_.reserve(matches);
  commit_provenance(provenance_count);
  history_.record(matches);
}

std::size_t EngineImpl::stage_batch(const Batch& batch, std::size_t staged) {
  batch_functional_.clear();
  batch_functional_index_.clear();
  std::size_t provenance_count = staged;
  reserve_for(batch.ops().size());
  for (const Batch::Op& op : batch.ops()) {
    if (!op.assert_it) {
      if (auto f = find(op.atom.predicate, op.atom.args); f && node(*f).premise) {
        change_premise(*f, false);
      }
      continue;
    }
    const FactId f = find_or_create(op.atom.predicate, op.atom.args);
    journal(f);  // its provenance changes even if its flag does not
    const PredicateData& p = pred(op.atom.predicate);
    if (p.functional_key >= 0) replace_same_key(f, p);
    change_premise(f, true);
    // Copied aside now (this may allocate); swapped in after the propagation (this cannot
    // throw). Reused slots keep their strings' capacity.
    if (batch_provenance_.size() <= provenance_count) batch_provenance_.emplace_back();
    if (batch_provenance_fact_.size() <= provenance_count) batch_provenance_fact_.emplace_back();
    batch_provenance_[provenance_count] = op.provenance;
    batch_provenance_fact_[provenance_count] = f;
    ++provenance_count;
  }
  if (provenance_.size() < nodes_size()) provenance_.resize(nodes_size());
  return provenance_count;
}

void EngineImpl::commit_provenance(std::size_t provenance_count) {
  // Nothing below throws. A premise retracted (or replaced) loses its provenance; an asserted
  // one takes the batch's, the last assert of a fact winning.
  for (auto [f, was_premise] : premise_undo_) {
    if (was_premise && !node(f).premise) {
      provenance_[f.value()].source.clear();
      provenance_[f.value()].time.reset();
      provenance_[f.value()].update.reset();
    }
  }
  for (std::size_t i = 0; i < provenance_count; ++i) {
    const FactId f = batch_provenance_fact_[i];
    if (node(f).premise) std::swap(provenance_[f.value()], batch_provenance_[i]);
  }
}

}  // namespace scenekb::engine::internal
