#include "join_cost.h"

#include <algorithm>
#include <bit>
#include <unordered_set>
#include <vector>

#include "engine_impl.h"

namespace scenekb::engine::internal {

namespace {

// An index with no bucket for this key yet (or no index at all) is measured on a sample:
// planning must not cost what the scan it avoids would.
constexpr std::size_t kSample = 256;

double sampled_rows_per_key(const EngineImpl& engine, const PredicateData& p,
                            const ScanShape& scan) {
  const std::size_t n = p.in_facts.size();
  const std::size_t stride = std::max<std::size_t>(1, n / kSample);
  std::size_t sampled = 0;
  std::size_t matching = 0;
  std::unordered_set<std::uint64_t> keys;
  const std::uint64_t wanted =
      scan.constant_args ? EngineImpl::index_key(*scan.constant_args, scan.known) : 0;
  for (std::size_t i = 0; i < n; i += stride) {
    const std::uint64_t key = EngineImpl::index_key(engine.args(p.in_facts[i]), scan.known);
    ++sampled;
    if (scan.constant_args) {
      matching += key == wanted ? 1 : 0;
    } else {
      keys.insert(key);
    }
  }
  if (sampled == 0) return 0;
  if (scan.constant_args) return static_cast<double>(n) * static_cast<double>(matching) / sampled;
  // The sample's facts per key: exact for a key with few values (all are in the sample) and
  // for one unique per fact, and low in between, which only makes the planner keep the key.
  return static_cast<double>(sampled) / static_cast<double>(keys.size());
}

}  // namespace

double estimated_scan_rows(const EngineImpl& engine, const ScanShape& scan) {
  const std::optional<PredicateId> id = engine.find_predicate(scan.predicate);
  if (!id) return 0;
  const PredicateData& p = engine.pred(*id);
  if (p.arity != scan.arity) return 0;  // the planner reports the arity error
  const auto n = static_cast<double>(p.in_facts.size());
  if (scan.known == 0) return scan.banded ? n * kBandFraction : n;
  if (std::popcount(scan.known) == scan.arity) return std::min(n, 1.0);  // one atom looked up
  for (const ArgIndex& index : p.indexes) {
    if (index.mask != scan.known) continue;
    if (scan.constant_args) {
      auto it = index.buckets.find(EngineImpl::index_key(*scan.constant_args, scan.known));
      return it == index.buckets.end() ? 0 : static_cast<double>(it->second.size());
    }
    // Empty buckets stay until a sweep, so this may count keys no fact has now: a low
    // estimate, which only makes the planner keep the key.
    return index.buckets.empty() ? 0 : n / static_cast<double>(index.buckets.size());
  }
  return sampled_rows_per_key(engine, p, scan);
}

}  // namespace scenekb::engine::internal
