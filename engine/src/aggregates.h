// Aggregate conditions, compiled into an auxiliary rule and a computed result predicate (see
// aggregates.cpp). Internal to the engine.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "compiled_rule.h"

namespace scenekb::engine::internal {

/// Variables the engine adds to an aggregate's conditions, spelled so that no rule can: its
/// value when that is an expression, and each wildcard of its patterns (numbered after it).
inline constexpr std::string_view kAggregateValue = "#value";
inline constexpr std::string_view kAggregateWildcard = "#_";

/// One aggregate condition taken out of a rule.
struct SplitAggregate {
  std::string name;      // of the auxiliary rule that supports the results
  Rule contributors;     // derives one contributor fact per solution
  Pattern result;        // group variables, then the result variable
  AggregateState state;  // predicates, rule and indexes still to be filled in
  // A count or sum whose group the rest of the rule binds: a group with no solution has the
  // value 0 (`block(?b), let ?n = count(on(_, ?b))` gives 0 for a block with nothing on it).
  bool zero_when_empty = false;
  std::size_t literal = 0;  // its index in the rule's body
};

/// The rules that give the zero-when-empty aggregates of `main` (split already) their 0: one
/// per non-empty subset of them, each with those aggregates' result patterns replaced by
/// "no solution" (a negated contributor pattern) and the result variable set to 0.
/// @throws RuleError for more than kMaxZeroAggregates of them in one rule.
inline constexpr std::size_t kMaxZeroAggregates = 4;
std::vector<Rule> zero_rules(const Rule& main, const std::vector<SplitAggregate>& split);

/// Replaces each aggregate condition of `rule` by a pattern on its result predicate.
/// @throws RuleError for an aggregate that cannot be computed (its group not bound inside
/// it, its result used inside it, a nested aggregate, ...).
std::vector<SplitAggregate> split_aggregates(Rule& rule);

/// The order of the comparisons: numbers by value (1 and 1.0 are equal), then symbols by
/// spelling, every number before every symbol. -1, 0 or 1.
int compare_terms(Term a, Term b, const SymbolTable& symbols);

/// compare_terms made total on distinct terms: of two equal numbers, the integer first.
int compare_exactly(Term a, Term b, const SymbolTable& symbols);

}  // namespace scenekb::engine::internal
