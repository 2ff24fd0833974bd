// Atoms: a predicate applied to terms. Facts are ground atoms.
#pragma once

#include <span>
#include <vector>

#include "scenekb/engine/id.h"
#include "scenekb/engine/term.h"

namespace scenekb::engine {

/// A ground atom that owns its arguments, e.g. `on(b2, b1)`.
struct Atom {
  PredicateId predicate;
  std::vector<Term> args;

  friend bool operator==(const Atom&, const Atom&) = default;
};

/// A ground atom whose arguments live elsewhere (in the engine or in a ChangeSet). Valid while
/// its owner is unchanged.
struct AtomView {
  PredicateId predicate;
  std::span<const Term> args;

  [[nodiscard]] Atom to_atom() const { return {predicate, {args.begin(), args.end()}}; }
};

}  // namespace scenekb::engine
