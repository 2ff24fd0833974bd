// Fixed-size runs of values in one growing array, recycled per run length.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

namespace scenekb::engine::internal {

/// Stores runs of `T` (a fact's arguments, a justification's antecedents) contiguously and
/// hands out their offsets. A released run goes on the free list of its length, and the
/// engine's runs come in few lengths (predicate arities, rule shapes), so after warm-up
/// storing a run allocates nothing and costs a copy.
///
/// Offsets stay valid as the arena grows; spans do not, so callers take a span only for as
/// long as they store no new run.
template <class T>
class SlotArena {
 public:
  using Offset = std::uint32_t;

  /// Copies `values` into a run of the same length and returns its offset.
  Offset store(std::span<const T> values) {
    const Offset begin = take(values.size());
    std::copy(values.begin(), values.end(), data_.begin() + begin);
    return begin;
  }

  /// A run of length `n` to fill through `at`.
  Offset allocate(std::size_t n) { return take(n); }
  [[nodiscard]] T* at(Offset begin) { return data_.data() + begin; }

  /// Makes the run at `begin` of length `n` available for reuse.
  /// Never throws: a run that cannot be recorded for lack of memory is leaked, not lost track
  /// of halfway (callers release while undoing a failed operation).
  void release(Offset begin, std::size_t n) noexcept {
    if (n == 0) return;
    try {
      if (free_.size() <= n) free_.resize(n + 1);
      free_[n].push_back(begin);
    } catch (...) {  // NOLINT(bugprone-empty-catch): leaking the run is the documented choice
    }
  }

  /// Drops every run.
  void clear() {
    data_.clear();
    free_.clear();
  }

  [[nodiscard]] std::span<const T> view(Offset begin, std::size_t n) const {
    return {data_.data() + begin, n};
  }
  [[nodiscard]] const T* data() const { return data_.data(); }

 private:
  Offset take(std::size_t n) {
    if (n == 0) return 0;
    if (free_.size() <= n) free_.resize(n + 1);
    if (!free_[n].empty()) {
      const Offset begin = free_[n].back();
      free_[n].pop_back();
      return begin;
    }
    if (n > kMaxOffset - data_.size()) throw std::length_error("arena offsets exhausted");
    const auto begin = static_cast<Offset>(data_.size());
    data_.resize(data_.size() + n);
    return begin;
  }

  static constexpr std::size_t kMaxOffset = std::numeric_limits<Offset>::max();
  std::vector<T> data_;
  std::vector<std::vector<Offset>> free_;  // by run length
};

}  // namespace scenekb::engine::internal
