#include "scenekb/engine/change_set.h"

#include <algorithm>

namespace scenekb::engine {

Change ChangeSet::operator[](std::size_t i) const {
  const Entry& e = entries_[i];
  return {e.fact, e.in,
          AtomView{e.predicate, std::span<const Term>(args_.data() + e.args_begin, e.arity)}};
}

bool ChangeSet::contains(const Atom& atom, bool in) const {
  return std::any_of(begin(), end(), [&](const Change& c) {
    return c.in == in && c.atom.predicate == atom.predicate &&
           std::equal(c.atom.args.begin(), c.atom.args.end(), atom.args.begin(), atom.args.end());
  });
}

std::size_t ChangeSet::count_in() const {
  return static_cast<std::size_t>(
      std::count_if(entries_.begin(), entries_.end(), [](const Entry& e) { return e.in; }));
}

std::size_t ChangeSet::count_out() const { return size() - count_in(); }

}  // namespace scenekb::engine
