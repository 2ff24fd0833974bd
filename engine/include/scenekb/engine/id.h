// Typed identifiers: small value types that cannot be confused with one another or with bare
// integers at compile time.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>

namespace scenekb::engine {

/// A 32-bit identifier tagged with the kind of thing it names. `Id<FactTag>` and
/// `Id<JustificationTag>` are distinct types, so a fact id cannot be passed where a
/// justification id is expected. A default-constructed id is invalid.
template <class Tag>
class Id {
 public:
  using Underlying = std::uint32_t;
  static constexpr Underlying kInvalid = std::numeric_limits<Underlying>::max();

  constexpr Id() = default;
  constexpr explicit Id(Underlying value) : value_(value) {}

  [[nodiscard]] constexpr Underlying value() const { return value_; }
  [[nodiscard]] constexpr bool valid() const { return value_ != kInvalid; }

  friend constexpr bool operator==(Id, Id) = default;
  friend constexpr bool operator<(Id a, Id b) { return a.value_ < b.value_; }

 private:
  Underlying value_ = kInvalid;
};

struct FactTag {};
struct JustificationTag {};
struct RuleTag {};
struct UpdateRuleTag {};
struct PredicateTag {};
struct SymbolTag {};

/// A node of the truth-maintenance network: a ground atom that is IN or OUT.
using FactId = Id<FactTag>;
/// One recorded derivation of a fact by a rule.
using JustificationId = Id<JustificationTag>;
/// A derivation rule (i-support, truth-maintained).
using RuleId = Id<RuleTag>;
/// An event-triggered update rule (o-support, persistent effects).
using UpdateRuleId = Id<UpdateRuleTag>;
/// A predicate: a name with a fixed arity.
using PredicateId = Id<PredicateTag>;
/// An interned symbol.
using SymbolId = Id<SymbolTag>;

}  // namespace scenekb::engine

// Specializing std::hash for a type of ours is what [namespace.std] allows.
template <class Tag>
struct std::hash<scenekb::engine::Id<Tag>> {  // NOLINT(bugprone-std-namespace-modification)
  std::size_t operator()(scenekb::engine::Id<Tag> id) const noexcept {
    return std::hash<std::uint32_t>{}(id.value());
  }
};
