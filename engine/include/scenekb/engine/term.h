// Terms: the values that atoms are made of. Interned symbols, 64-bit integers and doubles.
#pragma once

#include <bit>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "scenekb/engine/id.h"

namespace scenekb::engine {

/// A ground value: a symbol, an integer or a floating-point number. Trivially copyable, 16 bytes.
/// Two terms are equal when they have the same kind and value: `1` and `1.0` are different terms
/// (so `pose(b1, 1)` and `pose(b1, 1.0)` are different facts), while the arithmetic and
/// comparison built-ins promote integers to doubles.
class Term {
 public:
  enum class Kind : std::uint8_t { kSymbol, kInt, kFloat };

  constexpr Term() = default;

  static constexpr Term symbol(SymbolId id) { return {Kind::kSymbol, std::uint64_t{id.value()}}; }
  static constexpr Term integer(std::int64_t v) {
    return {Kind::kInt, static_cast<std::uint64_t>(v)};
  }
  /// `-0.0` is stored as `0.0` so that equal numbers are equal terms.
  static constexpr Term real(double v) {
    return {Kind::kFloat, std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v)};
  }

  [[nodiscard]] constexpr Kind kind() const { return kind_; }
  [[nodiscard]] constexpr bool is_symbol() const { return kind_ == Kind::kSymbol; }
  [[nodiscard]] constexpr bool is_int() const { return kind_ == Kind::kInt; }
  [[nodiscard]] constexpr bool is_float() const { return kind_ == Kind::kFloat; }
  [[nodiscard]] constexpr bool is_number() const { return kind_ != Kind::kSymbol; }

  /// @pre is_symbol()
  [[nodiscard]] constexpr SymbolId as_symbol() const {
    return SymbolId(static_cast<SymbolId::Underlying>(bits_));
  }
  /// @pre is_int()
  [[nodiscard]] constexpr std::int64_t as_int() const { return static_cast<std::int64_t>(bits_); }
  /// @pre is_float()
  [[nodiscard]] constexpr double as_float() const { return std::bit_cast<double>(bits_); }
  /// The numeric value as a double. @pre is_number()
  [[nodiscard]] constexpr double to_double() const {
    return kind_ == Kind::kInt ? static_cast<double>(as_int()) : as_float();
  }

  /// Bitwise on the payload: a fact's identity must be an equivalence relation, which NaN
  /// under IEEE equality is not.
  friend constexpr bool operator==(Term a, Term b) {
    return a.kind_ == b.kind_ && a.bits_ == b.bits_;
  }
  [[nodiscard]] constexpr std::uint64_t hash() const {
    // splitmix64 finaliser over the payload, salted by kind. Inline: joins hash terms per
    // candidate.
    std::uint64_t x = bits_ + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(kind_) + 1);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
  }

 private:
  constexpr Term(Kind kind, std::uint64_t bits) : kind_(kind), bits_(bits) {}

  Kind kind_ = Kind::kInt;
  std::uint64_t bits_ = 0;  // the integer, the double's bits, or the symbol id
};

/// Interns strings as symbols. Symbol ids are dense and stable for the table's lifetime.
class SymbolTable {
 public:
  SymbolId intern(std::string_view name);
  /// The id of `name` if it has been interned, else an invalid id.
  [[nodiscard]] SymbolId find(std::string_view name) const;
  /// @pre id was returned by this table.
  [[nodiscard]] const std::string& name(SymbolId id) const;
  [[nodiscard]] std::size_t size() const { return names_.size(); }

  /// A provisional name is one a what-if minted as a fresh identifier (Engine::what_if): it
  /// stays interned, so that the previewed change set can still be read, but the engine may
  /// mint it again, so that a real change gives the names its preview showed. Interning it
  /// (or the engine meeting it in an atom a caller gives) claims it: it is then a plain name.
  void mark_provisional(SymbolId id) { provisional_.insert(id.value()); }
  [[nodiscard]] bool is_provisional(SymbolId id) const {
    return !provisional_.empty() && provisional_.contains(id.value());
  }
  void claim(SymbolId id) {
    if (!provisional_.empty()) provisional_.erase(id.value());
  }

 private:
  std::deque<std::string> names_;  // deque: stable addresses for the string_view keys below
  std::unordered_map<std::string_view, SymbolId> ids_;
  std::unordered_set<SymbolId::Underlying> provisional_;
};

/// Writes a term as the rule language reads it: symbols bare (quoted if they are not plain
/// identifiers), integers in decimal, doubles with enough digits to round-trip.
std::string format_term(const Term& term, const SymbolTable& symbols);

}  // namespace scenekb::engine
