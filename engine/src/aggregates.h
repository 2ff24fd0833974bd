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
};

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
