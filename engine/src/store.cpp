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

std::uint64_t EngineImpl::index_key(std::span<const Term> args, std::uint64_t mask) {
  std::uint64_t h = 0x51ED270B27A2C4D1ULL;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if ((mask >> i) & 1U) h = hash_combine(h, args[i].hash());
  }
  return h;
}

std::optional<FactId> EngineImpl::find(PredicateId predicate, std::span<const Term> a,
                                       std::uint64_t hash) const {
  return atom_table_.find(hash, [&](FactId f) {
    const Node& n = nodes_[f.value()];
    // Same predicate, so same arity as `a`.
    return n.predicate == predicate && std::equal(a.begin(), a.end(), terms_.data() + n.args_begin);
  });
}

std::optional<FactId> EngineImpl::find(PredicateId predicate, std::span<const Term> a) const {
  return find(predicate, a, hash_atom(predicate, a));
}

FactId EngineImpl::find_or_create(PredicateId predicate, std::span<const Term> a) {
  const std::uint64_t hash = hash_atom(predicate, a);
  if (auto existing = find(predicate, a, hash)) return *existing;
  const std::uint32_t begin = terms_.store(a);
  FactId id;
  if (!free_nodes_.empty()) {
    id = free_nodes_.back();
    free_nodes_.pop_back();
    nodes_[id.value()].recycle();
  } else {
    // Fact ids are 32-bit; the last two values mean "none" and "premise".
    if (nodes_.size() >= FactId::kInvalid - 1) limit_exceeded("fact ids", FactId::kInvalid - 1);
    id = FactId(static_cast<FactId::Underlying>(nodes_.size()));
    nodes_.emplace_back();
  }
  Node& n = nodes_[id.value()];
  n.predicate = predicate;
  n.args_begin = begin;
  atom_table_.insert(hash, id);
  return id;
}

int EngineImpl::ensure_range(PredicateId predicate, const RangeKey& key) {
  PredicateData& p = pred(predicate);
  for (std::size_t i = 0; i < p.ranges.size(); ++i) {
    if (p.ranges[i].key == key) return static_cast<int>(i);
  }
  RangeIndex r;
  r.key = key;
  std::vector<RangeIndex::Entry> keys;
  for (FactId f : p.in_facts) {  // appended, then sorted once: inserting each would be O(n^2)
    double k = 0;
    double size = 0;
    if (key.of(args(f), k, size)) {
      r.key_size = std::max(r.key_size, size);
      keys.emplace_back(k, f);
    } else {
      r.insert_other(f);
    }
  }
  std::sort(keys.begin(), keys.end());
  r.assign_sorted(keys);
  p.ranges.push_back(std::move(r));
  return static_cast<int>(p.ranges.size() - 1);
}

void EngineImpl::list_fact(FactId f) {
  Node& n = nodes_[f.value()];
  if (n.listed_at != Node::kNotListed) return;
  if (listed_facts_ >= options_.max_facts && !undoing_what_if_) {
    limit_exceeded("max_facts", options_.max_facts);
  }
  PredicateData& p = pred(n.predicate);
  p.in_facts.push_back(f);
  n.listed_at = static_cast<std::uint32_t>(p.in_facts.size() - 1);
  ++listed_facts_;
  if (p.in_facts.size() > p.replan_above) note_drift(n.predicate);
  n.buckets.resize(p.indexes.size());
  const std::span<const Term> a = args(f);
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    std::vector<FactId>& bucket = p.indexes[i].buckets[bucket_key(p.indexes[i], a)];
    n.buckets[i] = {&bucket, static_cast<std::uint32_t>(bucket.size())};
    bucket.push_back(f);
  }
  for (RangeIndex& r : p.ranges) r.add(f, a);
}

void EngineImpl::unlist_from_ranges(PredicateData& p, FactId f, std::span<const Term> a) {
  for (RangeIndex& r : p.ranges) r.remove(f, a);
}

int EngineImpl::ensure_index(PredicateId predicate, std::uint64_t mask) {
  PredicateData& p = pred(predicate);
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    if (p.indexes[i].mask == mask && !p.indexes[i].grid) return static_cast<int>(i);
  }
  ArgIndex index;
  index.mask = mask;
  return add_index(p, std::move(index));
}

int EngineImpl::ensure_grid(PredicateId predicate, const GridCells& cells) {
  PredicateData& p = pred(predicate);
  for (std::size_t i = 0; i < p.indexes.size(); ++i) {
    if (p.indexes[i].grid == cells) return static_cast<int>(i);
  }
  ArgIndex index;
  index.grid = cells;
  return add_index(p, std::move(index));
}

int EngineImpl::add_index(PredicateData& p, ArgIndex index) {
  // Strong guarantee: everything that can throw happens before the first node is touched.
  p.indexes.reserve(p.indexes.size() + 1);
  for (FactId f : p.in_facts) nodes_[f.value()].buckets.reserve(p.indexes.size() + 1);
  std::vector<std::pair<std::vector<FactId>*, std::uint32_t>> slots;
  slots.reserve(p.in_facts.size());
  for (FactId f : p.in_facts) {
    std::vector<FactId>& bucket = index.buckets[bucket_key(index, args(f))];
    slots.emplace_back(&bucket, static_cast<std::uint32_t>(bucket.size()));
    bucket.push_back(f);
  }
  p.indexes.push_back(std::move(index));  // map nodes move with the map: bucket addresses hold
  for (std::size_t i = 0; i < p.in_facts.size(); ++i) {
    nodes_[p.in_facts[i].value()].buckets.push_back({slots[i].first, slots[i].second});
  }
  return static_cast<int>(p.indexes.size() - 1);
}

const std::vector<FactId>* EngineImpl::bucket(PredicateId predicate, int index,
                                              std::uint64_t key) const {
  const PredicateData& p = pred(predicate);
  if (index < 0) return &p.in_facts;
  const auto& buckets = p.indexes[static_cast<std::size_t>(index)].buckets;
  auto it = buckets.find(key);
  return it == buckets.end() ? nullptr : &it->second;
}

void EngineImpl::reserve_for(std::size_t new_facts) {
  // Geometric, so that a stream of big batches does not reallocate the node store each time.
  // An eighth more for what the batch derives, so that deriving does not double the store
  // (moving every node, holding old and new at once) right after this reservation.
  if (new_facts < 1024) return;
  const std::size_t want = nodes_.size() + new_facts + new_facts / 8;
  if (want > nodes_.capacity()) nodes_.reserve(std::max(want, 2 * nodes_.capacity()));
}

void EngineImpl::maybe_collect_garbage() {
  // OUT facts are not in any join list, so they cost only memory until swept; sweeping when
  // they could outnumber the live ones keeps that bounded at O(1) amortised per fact.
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
  for (PredicateData& p : predicates_) {
    for (ArgIndex& index : p.indexes) {
      std::erase_if(index.buckets, [](const auto& entry) { return entry.second.empty(); });
    }
  }
  if (!any) return;
  free_nodes_.reserve(nodes_.size());  // may throw: before anything changes
  atom_table_.erase_if([&](FactId f) { return dead[f.value()] != 0; });
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!dead[i]) continue;
    Node& n = nodes_[i];
    const auto arity = static_cast<std::size_t>(pred(n.predicate).arity);
    terms_.release(n.args_begin, arity);
    if (i < provenance_.size()) provenance_[i] = Provenance{};
    n.recycle();
    n.alive = false;
    free_nodes_.push_back(FactId(static_cast<FactId::Underlying>(i)));
  }
}

}  // namespace scenekb::engine::internal
