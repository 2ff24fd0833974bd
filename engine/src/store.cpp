// Facts, justifications and argument indexes: the storage under the truth-maintenance network.
#include <algorithm>

#include "engine_impl.h"

namespace scenekb::engine::internal {

std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t value) {
  return seed ^ (value + 0x9E3779B97F4A7C15ULL + (seed << 6) + (seed >> 2));
}

std::uint64_t hash_atom(PredicateId predicate, std::span<const Term> args) {
  std::uint64_t h = Term::integer(predicate.value()).hash();
  for (const Term& t : args) h = hash_combine(h, t.hash());
  return h;
}

std::uint64_t EngineImpl::index_key(std::span<const Term> args, std::uint32_t mask) {
  std::uint64_t h = 0x51ED270B27A2C4D1ULL;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if ((mask >> i) & 1U) h = hash_combine(h, args[i].hash());
  }
  return h;
}

std::span<const Term> EngineImpl::args(FactId f) const {
  const Node& n = nodes_[f.value()];
  return {args_.data() + n.args_begin, static_cast<std::size_t>(pred(n.predicate).arity)};
}

std::optional<FactId> EngineImpl::find(PredicateId predicate, std::span<const Term> a) const {
  auto [lo, hi] = atom_table_.equal_range(hash_atom(predicate, a));
  for (auto it = lo; it != hi; ++it) {
    const Node& n = nodes_[it->second.value()];
    if (n.predicate == predicate) {
      std::span<const Term> b = args(it->second);
      if (std::equal(a.begin(), a.end(), b.begin(), b.end())) return it->second;
    }
  }
  return std::nullopt;
}

FactId EngineImpl::find_or_create(PredicateId predicate, std::span<const Term> a) {
  if (auto existing = find(predicate, a)) return *existing;
  const auto arity = a.size();
  if (free_args_.size() <= arity) free_args_.resize(arity + 1);
  std::uint32_t begin = 0;
  if (arity > 0) {
    if (!free_args_[arity].empty()) {
      begin = free_args_[arity].back();
      free_args_[arity].pop_back();
    } else {
      begin = static_cast<std::uint32_t>(args_.size());
      args_.resize(args_.size() + arity);
    }
    std::copy(a.begin(), a.end(), args_.begin() + begin);
  }
  FactId id;
  if (!free_nodes_.empty()) {
    id = free_nodes_.back();
    free_nodes_.pop_back();
    nodes_[id.value()] = Node{};
  } else {
    id = FactId(static_cast<FactId::Underlying>(nodes_.size()));
    nodes_.emplace_back();
  }
  Node& n = nodes_[id.value()];
  n.predicate = predicate;
  n.args_begin = begin;
  atom_table_.emplace(hash_atom(predicate, a), id);
  PredicateData& p = pred(predicate);
  p.all.push_back(id);
  for (ArgIndex& index : p.indexes) index.buckets[index_key(a, index.mask)].push_back(id);
  return id;
}

int EngineImpl::ensure_index(PredicateId predicate, std::uint32_t mask) {
  PredicateData& p = pred(predicate);
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    if (p.indexes[i].mask == mask) return static_cast<int>(i);
  }
  ArgIndex index;
  index.mask = mask;
  for (FactId f : p.all) index.buckets[index_key(args(f), mask)].push_back(f);
  p.indexes.push_back(std::move(index));
  return static_cast<int>(p.indexes.size() - 1);
}

const std::vector<FactId>* EngineImpl::bucket(PredicateId predicate, int index,
                                              std::uint64_t key) const {
  const PredicateData& p = pred(predicate);
  if (index < 0) return &p.all;
  const auto& buckets = p.indexes[static_cast<std::size_t>(index)].buckets;
  auto it = buckets.find(key);
  return it == buckets.end() ? nullptr : &it->second;
}

namespace {

// Drops stale references once a list has doubled since it was last compacted, so lists of
// facts that stay IN for a long time do not grow without bound.
void push_ref(std::vector<JustRef>& refs, JustRef r, const EngineImpl& engine) {
  if (refs.size() >= 8 && refs.size() == refs.capacity()) {
    std::erase_if(refs, [&](JustRef x) { return !engine.live(x); });
  }
  refs.push_back(r);
}

}  // namespace

JustificationId EngineImpl::new_justification(RuleId rule, FactId head,
                                              std::span<const FactId> in,
                                              std::span<const FactId> out,
                                              std::span<const Term> bindings) {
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
  j.alive = true;
  j.in.assign(in.begin(), in.end());
  j.out.assign(out.begin(), out.end());
  j.bindings.assign(bindings.begin(), bindings.end());
  const JustRef ref{id, j.generation};
  for (FactId f : in) push_ref(nodes_[f.value()].consumers_in, ref, *this);
  for (FactId f : out) {
    Node& n = nodes_[f.value()];
    push_ref(n.consumers_out, ref, *this);
    ++n.out_refs;
  }
  nodes_[head.value()].justifications.push_back(id);
  return id;
}

void EngineImpl::delete_justification(JustificationId id) {
  Justification& j = justs_[id.value()];
  if (!j.alive) return;
  Node& head = nodes_[j.head.value()];
  auto& list = head.justifications;
  if (auto it = std::find(list.begin(), list.end(), id); it != list.end()) {
    *it = list.back();
    list.pop_back();
  }
  if (head.support == id) head.support = JustificationId();
  for (FactId f : j.out) --nodes_[f.value()].out_refs;
  j.alive = false;
  ++j.generation;
  // clear() keeps capacity: a reused slot does not allocate again.
  j.in.clear();
  j.out.clear();
  j.bindings.clear();
  free_justs_.push_back(id);
}

bool EngineImpl::justification_valid(JustificationId id) const {
  const Justification& j = justs_[id.value()];
  if (!j.alive) return false;
  for (FactId f : j.in) {
    if (nodes_[f.value()].label != Label::kIn) return false;
  }
  for (FactId f : j.out) {
    if (nodes_[f.value()].label != Label::kOut) return false;
  }
  return true;
}

void EngineImpl::maybe_collect_garbage() {
  if (garbage_candidates_ > options_.garbage_slack + live_nodes()) collect_garbage();
}

void EngineImpl::collect_garbage() {
  garbage_candidates_ = 0;
  std::vector<char> dead(nodes_.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Node& n = nodes_[i];
    if (!n.alive || n.premise || n.label != Label::kOut || !n.justifications.empty() ||
        n.out_refs != 0) {
      continue;
    }
    dead[i] = 1;
    any = true;
  }
  if (!any) return;
  for (auto it = atom_table_.begin(); it != atom_table_.end();) {
    it = dead[it->second.value()] ? atom_table_.erase(it) : std::next(it);
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!dead[i]) continue;
    Node& n = nodes_[i];
    const auto arity = static_cast<std::size_t>(pred(n.predicate).arity);
    if (arity > 0) free_args_[arity].push_back(n.args_begin);
    provenance_.erase(FactId(static_cast<FactId::Underlying>(i)));
    n = Node{};
    n.alive = false;
    free_nodes_.push_back(FactId(static_cast<FactId::Underlying>(i)));
  }
  for (PredicateData& p : predicates_) {
    std::erase_if(p.all, [&](FactId f) { return dead[f.value()] != 0; });
    for (ArgIndex& index : p.indexes) {
      for (auto it = index.buckets.begin(); it != index.buckets.end();) {
        std::erase_if(it->second, [&](FactId f) { return dead[f.value()] != 0; });
        it = it->second.empty() ? index.buckets.erase(it) : std::next(it);
      }
    }
  }
}

}  // namespace scenekb::engine::internal
