#include "scenekb/engine/term.h"

#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

#include "scenekb/engine/syntax.h"

namespace scenekb::engine {

SymbolId SymbolTable::intern(std::string_view name) {
  if (auto it = ids_.find(name); it != ids_.end()) {
    claim(it->second);
    return it->second;
  }
  SymbolId id(static_cast<SymbolId::Underlying>(names_.size()));
  names_.emplace_back(name);
  try {
    ids_.emplace(names_.back(), id);
  } catch (...) {
    names_.pop_back();  // else a later intern would give the name a second id
    throw;
  }
  return id;
}

SymbolId SymbolTable::find(std::string_view name) const {
  auto it = ids_.find(name);
  return it == ids_.end() ? SymbolId() : it->second;
}

const std::string& SymbolTable::name(SymbolId id) const { return names_.at(id.value()); }

std::string format_term(const Term& term, const SymbolTable& symbols) {
  switch (term.kind()) {
    case Term::Kind::kSymbol:
      return quote_symbol(symbols.name(term.as_symbol()));
    case Term::Kind::kInt:
      return std::to_string(term.as_int());
    case Term::Kind::kFloat: {
      double v = term.as_float();
      if (std::isnan(v)) return "nan";
      if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
      char buf[64];
      auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
      std::string s(buf, end);
      // Keep a float recognisable as one when read back: 1.0, not 1.
      if (s.find_first_of(".eE") == std::string::npos) s += ".0";
      return s;
    }
  }
  return {};
}

}  // namespace scenekb::engine
