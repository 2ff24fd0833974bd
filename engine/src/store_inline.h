// The store operations that truth maintenance calls once per fact or justification it
// touches. They are defined inline here, not in store.cpp, so that a cascade over thousands of
// facts does not pay a function call (and its register spills) for each of them.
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
  n.listed_at = Node::kNotListed;
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    std::vector<FactId>& bucket = *n.buckets[i].bucket;
    const FactId moved = bucket.back();
    bucket[n.buckets[i].pos] = moved;
    nodes_[moved.value()].buckets[i].pos = n.buckets[i].pos;
    bucket.pop_back();  // an empty bucket stays until a sweep: the key tends to come back
  }
  if (!p.ranges.empty()) unlist_from_ranges(p, f, args(f));
}

inline void EngineImpl::delete_justification(JustificationId id) {
  Justification& j = justs_[id.value()];
  if (!j.alive) return;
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
