#include "scenekb/engine/change_set.h"

#include <algorithm>
#include <unordered_map>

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

namespace {

bool same_atom(AtomView a, AtomView b) {
  return a.predicate == b.predicate &&
         std::equal(a.args.begin(), a.args.end(), b.args.begin(), b.args.end());
}

std::uint64_t atom_hash(AtomView a) {
  std::uint64_t h = a.predicate.value();
  for (const Term& t : a.args) h = h * 0x100000001B3ULL ^ t.hash();
  return h;
}

}  // namespace

ChangeSet ChangeSet::compose(const ChangeSet& first, const ChangeSet& second) {
  // Labels alternate, so an atom in both sets went one way and came back: it cancels.
  std::unordered_multimap<std::uint64_t, std::size_t> in_first;
  for (std::size_t i = 0; i < first.size(); ++i) in_first.emplace(atom_hash(first[i].atom), i);
  std::vector<char> cancelled(first.size(), 0);
  std::vector<std::size_t> kept_second;
  for (std::size_t j = 0; j < second.size(); ++j) {
    const Change c = second[j];
    bool cancels = false;
    auto [lo, hi] = in_first.equal_range(atom_hash(c.atom));
    for (auto it = lo; it != hi; ++it) {
      if (!cancelled[it->second] && same_atom(first[it->second].atom, c.atom)) {
        cancelled[it->second] = 1;
        cancels = true;
        break;
      }
    }
    if (!cancels) kept_second.push_back(j);
  }
  ChangeSet out;
  for (std::size_t i = 0; i < first.size(); ++i) {
    if (cancelled[i] == 0)
      out.add(first[i].fact, first[i].in, first[i].atom.predicate, first[i].atom.args);
  }
  for (std::size_t j : kept_second) {
    out.add(second[j].fact, second[j].in, second[j].atom.predicate, second[j].atom.args);
  }
  return out;
}

}  // namespace scenekb::engine
