// Join plans that follow the data. A rule's plans are made when it is added, from the sizes of
// the KB then (join_cost.h); a rule file is usually loaded before any fact, when every
// estimate is 0. So the plans of the rules that read a predicate are made again when the
// predicate's size has doubled (or halved) since: O(log n) times for n facts, at the start of
// an operation, never while a join runs. Only sizes decide, so the same operations give the
// same plans. Plans change the order in which a rule finds its matches, never which it finds.
#include <algorithm>
#include <cstdint>

#include "planner.h"

namespace scenekb::engine::internal {

void EngineImpl::refresh_plans() {
  // Collect first (this may throw, and changes nothing), then mark the predicates planned.
  std::vector<std::uint32_t> stale;
  for (PredicateId id : drifted_) {
    if (id.value() >= predicates_.size()) continue;  // declared by an operation rolled back
    for (const Trigger& t : pred(id).triggers) stale.push_back(t.rule.value());
  }
  for (PredicateId id : drifted_) {
    if (id.value() >= predicates_.size()) continue;
    PredicateData& p = pred(id);
    p.drifted = false;
    const std::size_t n = p.in_facts.size();
    const std::size_t floor = options_.replan_min_facts;  // SIZE_MAX: never
    p.replan_above = std::max(n > SIZE_MAX / 2 ? SIZE_MAX : 2 * n, floor);
    p.replan_below = n / 2 >= floor ? n / 2 : 0;
  }
  drifted_.clear();
  std::sort(stale.begin(), stale.end());
  stale.erase(std::unique(stale.begin(), stale.end()), stale.end());
  // If this throws (memory), the rules not yet replanned keep their plans, which are correct.
  for (std::uint32_t r : stale) {
    CompiledRule& rule = rules_[r];
    if (rule.alive && rule.aggregate < 0) replan(rule);
  }
}

void EngineImpl::replan(CompiledRule& rule) {
  Planner derive(*this, rule.derive_body, rule.slots, rule.constants, true, rule.location,
                 rule.positive_number, rule.negated_number);
  std::vector<Plan> plans;
  plans.reserve(rule.delta_plans.size());
  for (std::size_t i = 0; i < rule.derive_body.size(); ++i) {
    if (rule.positive_number[i] >= 0) plans.push_back(derive.plan(static_cast<int>(i), {}));
  }
  rule.delta_plans = std::move(plans);
  ++rule.stats.plans;
}

}  // namespace scenekb::engine::internal
