// The signed list of facts whose label changed in one engine operation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <vector>

#include "scenekb/engine/atom.h"
#include "scenekb/engine/id.h"

namespace scenekb::engine {

/// One label change: `fact` became IN (`in == true`) or OUT.
struct Change {
  FactId fact;
  bool in;
  AtomView atom;  // points into the ChangeSet, valid as long as it is
};

/// What an operation changed: every fact whose label differs between before and after, once.
/// A fact that was OUT and IN again within the operation (a premise replaced by an equal value,
/// a derivation that found other support) is not listed. A ChangeSet owns copies of the atoms,
/// so it stays meaningful after later operations even though fact ids of OUT facts may be reused.
class ChangeSet {
 public:
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  [[nodiscard]] Change operator[](std::size_t i) const;

  /// True if `atom` is listed with the given sign.
  [[nodiscard]] bool contains(const Atom& atom, bool in) const;
  [[nodiscard]] std::size_t count_in() const;
  [[nodiscard]] std::size_t count_out() const;

  class Iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = Change;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = Change;
    Iterator() = default;
    Iterator(const ChangeSet* set, std::size_t i) : set_(set), i_(i) {}
    Change operator*() const { return (*set_)[i_]; }
    Iterator& operator++() {
      ++i_;
      return *this;
    }
    Iterator operator++(int) {
      Iterator old = *this;
      ++i_;
      return old;
    }
    friend bool operator==(const Iterator&, const Iterator&) = default;

   private:
    const ChangeSet* set_ = nullptr;
    std::size_t i_ = 0;
  };
  [[nodiscard]] Iterator begin() const { return {this, 0}; }
  [[nodiscard]] Iterator end() const { return {this, entries_.size()}; }

  /// The net change of `first` followed by `second`: a fact that one lists and the other
  /// undoes (OUT then IN again, or IN then OUT) is not listed. For several operations that
  /// form one step, such as the removals and additions of a rule reload. Facts are matched by
  /// atom, not id, since ids of OUT facts may be reused between the two.
  static ChangeSet compose(const ChangeSet& first, const ChangeSet& second);

  /// Used by the engine to build the set.
  void add(FactId fact, bool in, PredicateId predicate, std::span<const Term> args) {
    const auto begin = static_cast<std::uint32_t>(args_.size());
    entries_.push_back({fact, in, predicate, begin, static_cast<std::uint32_t>(args.size())});
    args_.insert(args_.end(), args.begin(), args.end());
  }
  void reserve(std::size_t changes, std::size_t args) {
    entries_.reserve(changes);
    args_.reserve(args);
  }

 private:
  struct Entry {
    FactId fact;
    bool in;
    PredicateId predicate;
    std::uint32_t args_begin;
    std::uint32_t arity;
  };
  std::vector<Entry> entries_;
  std::vector<Term> args_;
};

}  // namespace scenekb::engine
