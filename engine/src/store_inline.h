// The store operations that truth maintenance calls once per fact or justification it
// touches, and that joins call once per match they find. They are defined inline here, not in
// store.cpp, so that a cascade over thousands of facts, or a join over many candidates, does
// not pay a function call (and its register spills) for each of them.
#pragma once

#include <algorithm>

#include "engine_impl.h"

namespace scenekb::engine::internal {

inline void EngineImpl::unlist_fact(FactId f) {
  Node& n = nodes_[f.value()];
  if (n.listed_at == Node::kNotListed) return;
  PredicateData& p = pred(n.predicate);
  const FactId last = p.in_facts.back();
  p.in_facts[n.listed_at] = last;
  nodes_[last.value()].listed_at = n.listed_at;
  p.in_facts.pop_back();
  if (p.in_facts.size() < p.replan_below) note_drift(n.predicate);
  n.listed_at = Node::kNotListed;
  --listed_facts_;
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    std::vector<FactId>& bucket = *n.buckets[i].bucket;
    const FactId moved = bucket.back();
    bucket[n.buckets[i].pos] = moved;
    nodes_[moved.value()].buckets[i].pos = n.buckets[i].pos;
    bucket.pop_back();  // an empty bucket stays until a sweep: the key tends to come back
  }
  if (!p.ranges.empty()) unlist_from_ranges(p, f, args(f));
}

// Drops stale references once a list has doubled since it was last compacted, so lists of
// facts that stay IN for a long time do not grow without bound.
inline void push_consumer_ref(std::vector<JustRef>& refs, JustRef r, const EngineImpl& engine) {
  if (refs.size() >= 8 && refs.size() == refs.capacity()) {
    std::erase_if(refs, [&](JustRef x) { return !engine.live(x); });
  }
  refs.push_back(r);
}

// Inline because joins record one justification per match they find: at ten blocks that is
// most of an update's work, and the call was a tenth of it.
inline JustificationId EngineImpl::new_justification(RuleId rule, FactId head,
                                                     std::span<const FactId> in,
                                                     std::span<const FactId> out,
                                                     std::span<const Term> bindings) {
  if (live_justifications_ >= options_.max_justifications && !undoing_what_if_) {
    limit_exceeded("max_justifications", options_.max_justifications);
  }
  JustificationId id;
  if (!free_justs_.empty()) {
    id = free_justs_.back();
    free_justs_.pop_back();
  } else {
    id = JustificationId(static_cast<JustificationId::Underlying>(justs_.size()));
    justs_.emplace_back();
  }
  Justification& j = justs_[id.value()];
  j.rule = rule;
  j.head = head;
  j.in_count = static_cast<std::uint16_t>(in.size());
  j.out_count = static_cast<std::uint16_t>(out.size());
  j.binding_count = static_cast<std::uint32_t>(bindings.size());
  // Allocate before releasing, so that an allocation that throws leaves the slot's runs
  // as they were.
  const std::uint32_t antecedents = j.in_count + j.out_count;
  if (j.antecedent_capacity < antecedents) {
    const std::uint32_t run = just_facts_.allocate(antecedents);
    just_facts_.release(j.antecedents, j.antecedent_capacity);
    j.antecedents = run;
    j.antecedent_capacity = antecedents;
  }
  if (j.binding_capacity < j.binding_count) {
    const std::uint32_t run = just_terms_.allocate(j.binding_count);
    just_terms_.release(j.bindings, j.binding_capacity);
    j.bindings = run;
    j.binding_capacity = j.binding_count;
  }
  // Plain loops: the lists are a handful of elements, shorter than a memmove call is worth.
  FactId* facts = just_facts_.at(j.antecedents);
  for (FactId f : in) *facts++ = f;
  for (FactId f : out) *facts++ = f;
  Term* values = just_terms_.at(j.bindings);
  for (const Term& t : bindings) *values++ = t;
  const JustRef ref{id, j.generation};
  for (FactId f : in) push_consumer_ref(nodes_[f.value()].consumers_in, ref, *this);
  for (FactId f : out) {
    Node& n = nodes_[f.value()];
    push_consumer_ref(n.consumers_out, ref, *this);
    ++n.out_refs;
  }
  nodes_[head.value()].justifications.push_back(id);
  j.alive = true;
  ++live_justifications_;
  return id;
}

inline void EngineImpl::delete_justification(JustificationId id) {
  Justification& j = justs_[id.value()];
  if (!j.alive) return;
  if (nodes_[j.head.value()].support == id) journal(j.head);  // before its support goes
  Node& head = nodes_[j.head.value()];
  auto& list = head.justifications;
  if (auto it = std::find(list.begin(), list.end(), id); it != list.end()) {
    *it = list.back();
    list.pop_back();
  }
  if (head.support == id) head.support = JustificationId();
  for (FactId f : out_list(j)) --nodes_[f.value()].out_refs;
  j.alive = false;
  ++j.generation;
  --live_justifications_;
  // The slot keeps its runs in the arenas for the next justification recorded in it.
  free_justs_.push_back(id);
}

inline bool EngineImpl::justification_valid(JustificationId id) const {
  const Justification& j = justs_[id.value()];
  if (!j.alive) return false;
  for (FactId f : in_list(j)) {
    if (nodes_[f.value()].label != Label::kIn) return false;
  }
  for (FactId f : out_list(j)) {
    if (nodes_[f.value()].label != Label::kOut) return false;
  }
  return true;
}

}  // namespace scenekb::engine::internal
