// RangeIndex: the ordered index of a predicate's IN facts by one argument, or by a linear form
// of several (`z + height`), for band scans.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "range_key.h"
#include "scenekb/engine/id.h"

namespace scenekb::engine::internal {

/// The IN facts of a predicate ordered by a numeric key. Facts without one (an argument that is
/// a symbol, NaN) are kept aside and always scanned.
///
/// A sorted sequence of sorted chunks of at most kChunk entries: a band is found by binary
/// searches over the chunks and within its end chunks, walking it reads contiguous memory,
/// and inserting or erasing moves at most a chunk's entries, so that loading a million facts
/// costs O(n log n) rather than the O(n^2) of one sorted vector. A scene's few thousand facts
/// fit in a handful of chunks, where this is a sorted vector in all but name.
class RangeIndex {
 public:
  using Entry = std::pair<double, FactId>;
  static constexpr std::size_t kChunk = 512;

  /// Entries lower <= key <= upper: from (chunk, position) `begin` to `end`, exclusive.
  struct Band {
    std::size_t begin_chunk = 0, begin_pos = 0, end_chunk = 0, end_pos = 0;
  };

  RangeKey key;
  // The largest `size` of a key inserted (RangeKey::of): a band is widened by a margin
  // relative to it. It never shrinks, which only widens bands.
  double key_size = 0;
  std::vector<FactId> others;

  /// Inserts `f` by its key, or among the others.
  void add(FactId f, std::span<const Term> args) {
    double k = 0;
    double size = 0;
    if (key.of(args, k, size)) {
      key_size = std::max(key_size, size);
      insert(k, f);
    } else {
      insert_other(f);
    }
  }
  void remove(FactId f, std::span<const Term> args) {
    double k = 0;
    double size = 0;
    if (key.of(args, k, size)) {
      erase(k, f);
    } else {
      erase_other(f);
    }
  }

  void insert(double key, FactId f) {
    const Entry e{key, f};
    if (chunks_.empty()) {
      chunks_.emplace_back().push_back(e);
      return;
    }
    std::size_t c = chunks_.size() == 1 ? 0 : chunk_for(e);  // one chunk: no search
    if (c == chunks_.size()) c = chunks_.size() - 1;
    std::vector<Entry>& v = chunks_[c];
    v.insert(std::lower_bound(v.begin(), v.end(), e), e);
    if (v.size() > kChunk) {
      std::vector<Entry> upper(v.begin() + static_cast<long>(v.size() / 2), v.end());
      chunks_.insert(chunks_.begin() + static_cast<long>(c) + 1, std::move(upper));
      chunks_[c].resize(chunks_[c].size() / 2);
    }
  }

  void erase(double key, FactId f) {
    const Entry e{key, f};
    const std::size_t c = chunks_.size() == 1 ? 0 : chunk_for(e);
    if (c == chunks_.size()) return;
    std::vector<Entry>& v = chunks_[c];
    auto it = std::lower_bound(v.begin(), v.end(), e);
    if (it == v.end() || *it != e) return;
    v.erase(it);
    if (v.empty()) chunks_.erase(chunks_.begin() + static_cast<long>(c));
  }

  void insert_other(FactId f) { others.push_back(f); }
  void erase_other(FactId f) {
    auto it = std::find(others.begin(), others.end(), f);
    if (it == others.end()) return;
    *it = others.back();
    others.pop_back();
  }

  /// Replaces the contents with `sorted` (ascending), in half-full chunks.
  void assign_sorted(const std::vector<Entry>& sorted) {
    chunks_.clear();
    for (std::size_t i = 0; i < sorted.size(); i += kChunk / 2) {
      const std::size_t end = std::min(sorted.size(), i + kChunk / 2);
      chunks_.emplace_back(sorted.begin() + static_cast<long>(i),
                           sorted.begin() + static_cast<long>(end));
    }
  }

  void clear() {
    chunks_.clear();
    others.clear();
  }

  [[nodiscard]] Band band(double lower, double upper) const {
    Band b;
    if (chunks_.size() == 1) {  // a scene's predicates: two binary searches, as a plain vector
      const auto& v = chunks_.front();
      const auto begin = std::lower_bound(v.begin(), v.end(), lower,
                                          [](const Entry& e, double x) { return e.first < x; });
      const auto end = std::upper_bound(begin, v.end(), upper,
                                        [](double x, const Entry& e) { return x < e.first; });
      b.begin_pos = static_cast<std::size_t>(begin - v.begin());
      b.end_pos = static_cast<std::size_t>(end - v.begin());
      return b;
    }
    b.begin_chunk = first_chunk_reaching(lower);
    if (b.begin_chunk < chunks_.size()) {
      const auto& v = chunks_[b.begin_chunk];
      b.begin_pos = static_cast<std::size_t>(
          std::lower_bound(v.begin(), v.end(), lower,
                           [](const Entry& e, double x) { return e.first < x; }) -
          v.begin());
    }
    // The first chunk with an entry above `upper`, and in it the first such entry.
    auto c =
        std::upper_bound(chunks_.begin() + static_cast<long>(b.begin_chunk), chunks_.end(), upper,
                         [](double x, const std::vector<Entry>& v) { return x < v.back().first; });
    b.end_chunk = static_cast<std::size_t>(c - chunks_.begin());
    if (b.end_chunk < chunks_.size()) {
      const auto& v = chunks_[b.end_chunk];
      const std::size_t from = b.end_chunk == b.begin_chunk ? b.begin_pos : 0;
      b.end_pos = static_cast<std::size_t>(
          std::upper_bound(v.begin() + static_cast<long>(from), v.end(), upper,
                           [](double x, const Entry& e) { return x < e.first; }) -
          v.begin());
    }
    return b;
  }

  /// How many entries `b` holds, counting no further than `cap` (comparing bands needs no
  /// exact count beyond the best one so far).
  [[nodiscard]] std::size_t count(const Band& b, std::size_t cap) const {
    if (b.begin_chunk >= b.end_chunk) {
      return b.begin_chunk == b.end_chunk ? b.end_pos - std::min(b.begin_pos, b.end_pos) : 0;
    }
    std::size_t n = chunks_[b.begin_chunk].size() - b.begin_pos;
    for (std::size_t c = b.begin_chunk + 1; c < b.end_chunk && n <= cap; ++c) {
      n += chunks_[c].size();
    }
    if (b.end_chunk < chunks_.size()) n += b.end_pos;
    return n;
  }

  /// Calls f(fact) for each entry of `b`, in key order.
  template <class F>
  void for_each(const Band& b, F f) const {
    if (b.begin_chunk == b.end_chunk && b.begin_chunk < chunks_.size()) {  // within one chunk
      const Entry* v = chunks_[b.begin_chunk].data();
      for (std::size_t i = b.begin_pos; i < b.end_pos; ++i) f(v[i].second);
      return;
    }
    for (std::size_t c = b.begin_chunk; c < chunks_.size() && c <= b.end_chunk; ++c) {
      const auto& v = chunks_[c];
      const std::size_t from = c == b.begin_chunk ? b.begin_pos : 0;
      const std::size_t to = c == b.end_chunk ? b.end_pos : v.size();
      for (std::size_t i = from; i < to; ++i) f(v[i].second);
    }
  }

  /// The least and greatest key, false if there is none.
  bool extent(double& lo, double& hi) const {
    if (chunks_.empty()) return false;
    lo = chunks_.front().front().first;
    hi = chunks_.back().back().first;
    return true;
  }

  [[nodiscard]] std::size_t size() const {
    std::size_t n = 0;
    for (const auto& v : chunks_) n += v.size();
    return n;
  }

 private:
  // The first chunk whose last entry is not below `e`; chunks_.size() if none.
  [[nodiscard]] std::size_t chunk_for(const Entry& e) const {
    return static_cast<std::size_t>(
        std::lower_bound(chunks_.begin(), chunks_.end(), e,
                         [](const std::vector<Entry>& v, const Entry& x) { return v.back() < x; }) -
        chunks_.begin());
  }
  // The first chunk whose last key is >= `key`.
  [[nodiscard]] std::size_t first_chunk_reaching(double key) const {
    return static_cast<std::size_t>(
        std::lower_bound(chunks_.begin(), chunks_.end(), key,
                         [](const std::vector<Entry>& v, double x) { return v.back().first < x; }) -
        chunks_.begin());
  }

  std::vector<std::vector<Entry>> chunks_;  // each sorted and non-empty, in order
};

}  // namespace scenekb::engine::internal
