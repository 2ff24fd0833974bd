// Recovery from an operation that threw halfway: the truth-maintenance network is rebuilt
// from the premises and the rules, which the failed operation's undo has put back. Rebuilding
// costs as much as deriving the whole knowledge base once, and only failures pay it: the
// normal path keeps no undo log of the network, only of the premise flags.
#include <map>

#include "engine_impl.h"
#include "store_inline.h"

namespace scenekb::engine::internal {

void EngineImpl::check_usable() const {
  if (failed_) {
    throw EngineError("this engine could not undo a failed operation (" + failure_ +
                      ") and refuses every call since");
  }
}

void EngineImpl::rebuild() {
  for (FactId f : touched_) node(f).touched = false;
  touched_.clear();
  for (auto& v : gain_) v.clear();
  for (auto& v : loss_) v.clear();
  for (auto& v : deltas_) v.clear();
  unknown_.clear();
  retry_.clear();
  work_.clear();
  doomed_.clear();
  in_gain_phase_ = false;
  for (AggregateState& a : aggregates_) a.changed.clear();
  justs_.clear();
  free_justs_.clear();
  just_facts_.clear();
  just_terms_.clear();
  live_justifications_ = 0;
  listed_facts_ = 0;
  for (PredicateData& p : predicates_) {
    p.premises = 0;
    p.in_facts.clear();
    for (ArgIndex& index : p.indexes) index.buckets.clear();
    for (RangeIndex& range : p.ranges) range.clear();
  }
  for (Node& n : nodes_) {
    n.label = Label::kOut;
    n.support = JustificationId();
    n.level = 0;
    n.seq = 0;
    n.justifications.clear();
    n.consumers_in.clear();
    n.consumers_out.clear();
    n.out_refs = 0;
    n.listed_at = Node::kNotListed;
    n.buckets.clear();
  }
  // Derive everything again: premises are gain candidates, as if asserted in one batch, and
  // rules without a positive condition (nothing would trigger them) are matched once.
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].alive && nodes_[i].premise) {
      ++pred(nodes_[i].predicate).premises;
      note_gain_candidate(FactId(static_cast<FactId::Underlying>(i)));
    }
  }
  for (const CompiledRule& r : rules_) {
    if (r.alive && r.positive.empty()) match_full(r.id);
  }
  propagate();
  for (FactId f : touched_) node(f).touched = false;
  touched_.clear();
}

void EngineImpl::limit_exceeded(const char* limit, std::size_t value) const {
  // The likely runaway: the rule with the most justifications so far.
  std::map<std::uint32_t, std::size_t> per_rule;
  for (const Justification& j : justs_) {
    if (!j.alive) continue;
    const CompiledRule& r = rules_[j.rule.value()];
    ++per_rule[r.auxiliary ? r.parent.value() : r.id.value()];
  }
  std::size_t most = 0;
  const CompiledRule* culprit = nullptr;
  for (auto [rule, count] : per_rule) {
    if (count > most) {
      most = count;
      culprit = &rules_[rule];
    }
  }
  std::string message = "the operation would exceed " + std::string(limit) + " = " +
                        std::to_string(value) + " (EngineOptions) and was undone";
  if (culprit == nullptr) {
    throw ResourceLimitError(message, limit, value, "", {});
  }
  message += "; rule '" + culprit->source.name + "' had made " + std::to_string(most) +
             " justifications, the most of any rule: does it run away (a closure over a long "
             "chain, a cross product)?";
  throw ResourceLimitError(message, limit, value, culprit->source.name, culprit->source.location);
}

}  // namespace scenekb::engine::internal
