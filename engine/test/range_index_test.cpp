// White-box: the chunked ordered index against a plain sorted reference, through thousands
// of random inserts and erases (many chunks, equal keys across chunk boundaries), checking
// every band's contents and count after each step.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "range_index.h"

namespace scenekb::engine::internal {
namespace {

std::vector<FactId> band_of(const RangeIndex& r, const RangeIndex::Band& b) {
  std::vector<FactId> out;
  r.for_each(b, [&](FactId f) { out.push_back(f); });
  return out;
}

std::vector<FactId> expected_band(const std::set<RangeIndex::Entry>& ref, double lo, double hi) {
  std::vector<FactId> out;
  for (const auto& [key, fact] : ref) {
    if (key >= lo && key <= hi) out.push_back(fact);
  }
  return out;
}

TEST(RangeIndex, BandsAndCountsMatchASortedReferenceThroughRandomInsertsAndErases) {
  std::mt19937_64 rng(7);
  RangeIndex index;
  std::set<RangeIndex::Entry> ref;
  std::uniform_int_distribution<int> key(0, 300);  // few keys: long runs of equal keys
  std::uint32_t next = 0;
  for (int step = 0; step < 6000; ++step) {
    if (ref.empty() || rng() % 3 != 0) {
      const RangeIndex::Entry e{key(rng) * 0.5, FactId(next++)};
      index.insert(e.first, e.second);
      ref.insert(e);
    } else {
      auto it = ref.begin();
      std::advance(it, static_cast<long>(rng() % ref.size()));
      index.erase(it->first, it->second);
      ref.erase(it);
    }
    if (step % 97 != 0) continue;
    ASSERT_EQ(index.size(), ref.size());
    for (int q = 0; q < 20; ++q) {
      double lo = key(rng) * 0.5 - 0.25;
      double hi = lo + (rng() % 60) * 0.5;
      if (q == 0) hi = lo - 1;  // an empty band
      const RangeIndex::Band b = index.band(lo, hi);
      const std::vector<FactId> want = expected_band(ref, lo, hi);
      ASSERT_EQ(band_of(index, b), want) << "band [" << lo << ", " << hi << "]";
      ASSERT_EQ(index.count(b, SIZE_MAX), want.size());
      ASSERT_GE(index.count(b, 3), std::min<std::size_t>(want.size(), 4));
    }
  }
  EXPECT_GT(ref.size(), 3 * RangeIndex::kChunk);  // the walk did cross many chunks
}

TEST(RangeIndex, AssignSortedThenEditKeepsOrder) {
  std::vector<RangeIndex::Entry> sorted;
  sorted.reserve(2000);
  for (std::uint32_t i = 0; i < 2000; ++i) sorted.emplace_back(i / 3, FactId(i));
  RangeIndex index;
  index.assign_sorted(sorted);
  index.erase(5, FactId(15));
  index.insert(5, FactId(9999));
  const std::vector<FactId> five = band_of(index, index.band(5, 5));
  EXPECT_EQ(five, (std::vector<FactId>{FactId(16), FactId(17), FactId(9999)}));
}

}  // namespace
}  // namespace scenekb::engine::internal
