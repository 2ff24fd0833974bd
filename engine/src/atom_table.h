// The map from a ground atom to its fact: an open-addressing hash table of (hash, fact) slots.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "scenekb/engine/id.h"

namespace scenekb::engine::internal {

/// Finds the fact of an atom by the atom's 64-bit hash. Atoms themselves live in the engine's
/// node store, so a lookup passes a predicate `same(fact)` that compares the stored atom with
/// the one sought; the table only narrows candidates to those with an equal hash.
///
/// Why not std::unordered_multimap: every head a rule derives and every fully known pattern
/// is looked up here, several times per update. Linear probing over a flat array of 16-byte
/// slots costs one or two cache lines and no pointer chasing per lookup, and inserting
/// allocates only when the table grows. Erasure is rare (garbage collection), so it rebuilds
/// the table instead of keeping tombstones.
class AtomTable {
 public:
  template <class Same>
  [[nodiscard]] std::optional<FactId> find(std::uint64_t hash, Same same) const {
    if (slots_.empty()) return std::nullopt;
    for (std::size_t i = hash & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (!s.fact.valid()) return std::nullopt;
      if (s.hash == hash && same(s.fact)) return s.fact;
    }
  }

  /// Adds `fact` under `hash`; the caller has checked that its atom is not present.
  void insert(std::uint64_t hash, FactId fact) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    place(hash, fact);
    ++size_;
  }

  /// Removes every fact for which `dead(fact)` holds.
  template <class Dead>
  void erase_if(Dead dead) {
    std::vector<Slot> fresh(slots_.size());  // may throw: before anything changes
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.swap(fresh);
    size_ = 0;
    for (const Slot& s : old) {
      if (s.fact.valid() && !dead(s.fact)) {
        place(s.hash, s.fact);
        ++size_;
      }
    }
  }

  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t hash = 0;
    FactId fact;  // invalid: the slot is empty
  };

  void place(std::uint64_t hash, FactId fact) {
    std::size_t i = hash & mask_;
    while (slots_[i].fact.valid()) i = (i + 1) & mask_;
    slots_[i] = {hash, fact};
  }

  void grow() {
    std::vector<Slot> bigger(slots_.empty() ? 64 : 2 * slots_.size());  // may throw: first
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.swap(bigger);
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.fact.valid()) place(s.hash, s.fact);
    }
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace scenekb::engine::internal
