// Reading ground atoms from text: `on(b1, b2)`, `pose(b1, 0.1, -2, 3e-2)`, `label('a b')`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "scenekb/engine/term.h"

namespace scenekb::engine::internal {

struct ParsedAtom {
  std::string predicate;
  std::vector<Term> args;
};

/// @throws ParseError with the 1-based column of the problem.
ParsedAtom parse_atom(std::string_view text, SymbolTable& symbols);

}  // namespace scenekb::engine::internal
