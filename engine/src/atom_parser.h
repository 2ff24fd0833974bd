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
/// The same, interning nothing: `unknown_symbol` is set if a symbol is not in `symbols` (its
/// argument is then a placeholder). Costs the text, not the table.
ParsedAtom parse_known_atom(std::string_view text, const SymbolTable& symbols,
                            bool& unknown_symbol);

}  // namespace scenekb::engine::internal
