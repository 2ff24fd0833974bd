// Justification-based truth maintenance.
//
// One operation (a batch of premise changes, a rule added or removed) collects, per stratum,
// facts that may gain support and facts whose support may be gone. Strata are then processed
// in order, so every negated fact is final before the justifications that negate it are judged.
// Within a stratum (which has no negation inside it):
//
//  1. Gain: candidates that are OUT and now have a valid justification (or are premises) become
//     IN. Every fact that becomes IN is matched, semi-naively, against the rules that read it;
//     the new justifications make their heads IN, and so on to a fixpoint.
//  2. Loss: a fact whose support (its well-founded justification, or its premise flag) is no
//     longer valid becomes UNKNOWN, and so does every fact of the stratum whose support used it,
//     transitively. Each UNKNOWN fact then looks for another justification whose in-list is IN
//     (not UNKNOWN, which keeps support well-founded through cycles); finding one makes it IN
//     and lets the facts that depend on it try again. What stays UNKNOWN becomes OUT, and the
//     justifications that used it are deleted.
//     Shortcut: a fact left with no justification at all (a retracted premise nothing derives,
//     or a fact whose every justification used a fact that went OUT) cannot be re-supported,
//     so it goes OUT at once and takes its consumers with it. A collapsing tower thus costs
//     one pass per fact instead of the UNKNOWN round trip.
//
// Gain runs before loss so that replacing a premise by a new value (a moved block) derives the
// facts that still hold before the old value's consequences are examined: they find the new
// support at once, do not flap, and do not drag their own consequences through the loss step.
// The cost of an operation is proportional to the facts and justifications it touches.
#include <algorithm>
#include <limits>

#include "engine_impl.h"
#include "store_inline.h"

namespace scenekb::engine::internal {

namespace {
constexpr std::uint32_t kNoLimit = std::numeric_limits<std::uint32_t>::max();
}  // namespace

void EngineImpl::ensure_strata(int stratum) {
  const auto n = static_cast<std::size_t>(stratum) + 1;
  if (gain_.size() < n) {
    // gain_ last: propagate() walks gain_.size() strata, which the others then all have.
    loss_.resize(n);
    deltas_.resize(n);
    gain_.resize(n);
  }
}

void EngineImpl::begin_operation() {
  // Inside a what-if the store is not swept (the journal names facts by id) and plans are not
  // remade (a preview must leave the plans as they were, and they only change the order).
  if (what_if_) {
    touched_.clear();
    return;
  }
  maybe_collect_garbage();
  if (!drifted_.empty()) refresh_plans();
  touched_.clear();
}

void EngineImpl::touch(FactId f) {
  journal(f);
  Node& n = node(f);
  if (n.touched) return;
  n.touched = true;
  n.label_before = n.label;
  touched_.push_back(f);
}

void EngineImpl::note_loss_candidate(FactId f) {
  loss_[static_cast<std::size_t>(pred(node(f).predicate).stratum)].push_back(f);
}

void EngineImpl::note_gain_candidate(FactId f) {
  gain_[static_cast<std::size_t>(pred(node(f).predicate).stratum)].push_back(f);
}

void EngineImpl::set_premise(FactId f, bool premise) {
  if (node(f).premise == premise) return;
  journal(f);
  Node& n = node(f);
  n.premise = premise;
  PredicateData& p = pred(n.predicate);
  if (premise) {
    ++p.premises;
  } else {
    --p.premises;
  }
  if (premise) {
    if (n.label == Label::kIn) {
      n.support = kPremiseSupport;  // the strongest support there is
    } else {
      note_gain_candidate(f);
    }
  } else {
    if (n.support == kPremiseSupport) n.support = JustificationId();
    if (n.label == Label::kIn) note_loss_candidate(f);
    ++garbage_candidates_;
  }
}

void EngineImpl::on_new_justification(JustificationId j) {
  const FactId head = just(j).head;
  if (node(head).label != Label::kOut) return;
  if (!in_gain_phase_) {
    // Adding a rule matches it against the present facts before propagating; judging its
    // conclusions waits for their stratum.
    note_gain_candidate(head);
    return;
  }
  if (justification_valid(j)) make_in(head, j);
}

bool EngineImpl::has_valid_support(const Node& n) const {
  if (n.support == kPremiseSupport) return n.premise;
  return n.support.valid() && justification_valid(n.support);
}

JustificationId EngineImpl::find_support(FactId f, std::uint32_t below, std::uint32_t* level,
                                         bool* any_valid) const {
  const Node& n = node(f);
  if (n.premise) {
    *level = 0;
    return kPremiseSupport;
  }
  for (JustificationId j : n.justifications) {
    if (!justification_valid(j)) continue;
    if (any_valid != nullptr) *any_valid = true;
    std::uint32_t top = 0;
    for (FactId a : in_list(just(j))) top = std::max(top, node(a).level);
    if (top < below) {
      *level = top + 1;
      return j;
    }
  }
  return {};
}

void EngineImpl::make_in(FactId f, JustificationId support) {
  touch(f);
  std::uint32_t level = 0;  // premises
  if (support != kPremiseSupport) {
    level = 1;
    for (FactId a : in_list(just(support))) level = std::max(level, node(a).level + 1);
  }
  list_fact(f);
  Node& n = node(f);
  n.label = Label::kIn;
  n.support = support;
  n.level = level;
  n.seq = ++seq_;
  note_contributor(f, pred(n.predicate));
  for (int stratum : pred(n.predicate).trigger_strata) {
    deltas_[static_cast<std::size_t>(stratum)].push_back({f, n.seq});
  }
  // Justifications that needed this fact absent lose their validity (higher strata only).
  auto& refs = n.consumers_out;
  std::erase_if(refs, [&](JustRef r) { return !live(r); });
  for (JustRef r : refs) {
    const FactId head = just(r.id).head;
    const Node& h = node(head);
    if (h.label == Label::kIn && h.support == r.id) note_loss_candidate(head);
  }
}

void EngineImpl::make_out(FactId first) {
  doomed_.push_back(first);
  while (!doomed_.empty()) {
    const FactId f = doomed_.back();
    doomed_.pop_back();
    touch(f);
    unlist_fact(f);
    Node& n = node(f);
    n.label = Label::kOut;
    n.support = JustificationId();
    ++garbage_candidates_;
    note_contributor(f, pred(n.predicate));
    // Justifications that used this fact can never be valid again: delete them. (If it comes
    // back IN, matching it as a delta re-derives them.) A head left with no justification
    // and no premise flag has nothing that could hold it, so it goes OUT at once, whatever
    // its stratum, without the UNKNOWN round trip; a head with others left re-examines its
    // support in the loss step of its stratum.
    // delete_justification creates no facts and leaves consumer lists alone, so the list can
    // be walked in place; clear() then keeps its capacity for when the fact returns.
    for (JustRef r : n.consumers_in) {
      if (!live(r)) continue;
      const FactId head = just(r.id).head;
      const bool was_support = node(head).support == r.id;
      delete_justification(r.id);
      const Node& h = node(head);
      if (h.label == Label::kOut) continue;
      if (!h.premise && h.justifications.empty()) {
        doomed_.push_back(head);
      } else if (was_support && h.label == Label::kIn) {
        note_loss_candidate(head);
      }
    }
    Node& m = node(f);
    m.consumers_in.clear();
    // Justifications that needed it absent may be valid now.
    if (m.consumers_out.empty()) continue;
    std::erase_if(m.consumers_out, [&](JustRef r) { return !live(r); });
    for (JustRef r : m.consumers_out) {
      const FactId head = just(r.id).head;
      if (node(head).label == Label::kOut) note_gain_candidate(head);
    }
  }
}

void EngineImpl::gain_phase(int stratum) {
  const auto s = static_cast<std::size_t>(stratum);
  in_gain_phase_ = true;
  for (std::size_t i = 0; i < gain_[s].size(); ++i) {
    const FactId f = gain_[s][i];
    if (node(f).label != Label::kOut) continue;
    std::uint32_t level = 0;
    JustificationId support = find_support(f, kNoLimit, &level);
    if (support.valid()) make_in(f, support);
  }
  gain_[s].clear();
  // deltas_[s] grows while it is walked: new conclusions of this stratum are deltas too.
  for (std::size_t i = 0; i < deltas_[s].size(); ++i) {
    const Pending p = deltas_[s][i];
    const Node& n = node(p.fact);
    if (n.label != Label::kIn || n.seq != p.seq) continue;
    const PredicateId predicate = n.predicate;
    const std::size_t trigger_count = pred(predicate).triggers.size();
    for (std::size_t t = 0; t < trigger_count; ++t) {
      const Trigger trigger = pred(predicate).triggers[t];
      const CompiledRule& rule = rules_[trigger.rule.value()];
      if (pred(rule.head).stratum != stratum) continue;
      match_delta(trigger.rule, trigger.position, p.fact);
    }
  }
  deltas_[s].clear();
  in_gain_phase_ = false;
}

// `f`'s support is no longer valid. If another justification rests only on facts of lower
// level (so cannot rest on `f`), switch to it; otherwise `f` is UNKNOWN.
void EngineImpl::lose_support(FactId f) {
  journal(f);
  std::uint32_t level = 0;
  bool any_valid = false;
  JustificationId other = find_support(f, node(f).level, &level, &any_valid);
  Node& n = node(f);
  if (other.valid()) {
    n.support = other;
    n.level = level;
    return;
  }
  touch(f);
  n.label = Label::kUnknown;
  unknown_.push_back(f);
  work_.push_back(f);
  // A justification that is invalid now can become valid in this step only when one of its
  // antecedents is restored, which re-queues this fact; so only a fact with a valid but too
  // high justification needs to be tried again from the start.
  if (any_valid) retry_.push_back(f);
}

void EngineImpl::loss_phase(int stratum) {
  const auto s = static_cast<std::size_t>(stratum);
  unknown_.clear();
  work_.clear();
  // loss_[s] grows while it is walked: facts going OUT at once note their consumers.
  for (std::size_t i = 0; i < loss_[s].size(); ++i) {
    const FactId f = loss_[s][i];
    const Node& n = node(f);
    if (n.label != Label::kIn || has_valid_support(n)) continue;
    if (n.justifications.empty()) {
      make_out(f);  // a retracted premise that nothing derives
    } else {
      lose_support(f);
    }
  }
  loss_[s].clear();
  // Everything of this stratum whose support rests on an UNKNOWN fact loses it too.
  while (!work_.empty()) {
    const FactId g = work_.back();
    work_.pop_back();
    for (JustRef r : node(g).consumers_in) {
      if (!live(r)) continue;
      const FactId head = just(r.id).head;
      const Node& h = node(head);
      if (h.label != Label::kIn || h.support != r.id || pred(h.predicate).stratum != stratum) {
        continue;
      }
      lose_support(head);
    }
  }
  // Re-support from facts that are definitely IN.
  work_.swap(retry_);
  retry_.clear();
  while (!work_.empty()) {
    const FactId u = work_.back();
    work_.pop_back();
    if (node(u).label != Label::kUnknown) continue;
    std::uint32_t level = 0;
    JustificationId support = find_support(u, kNoLimit, &level);
    if (!support.valid()) continue;
    Node& n = node(u);
    n.label = Label::kIn;
    n.support = support;
    n.level = level;
    for (JustRef r : n.consumers_in) {
      if (!live(r)) continue;
      const FactId head = just(r.id).head;
      if (node(head).label == Label::kUnknown) work_.push_back(head);
    }
  }
  for (FactId u : unknown_) {
    if (node(u).label == Label::kUnknown) make_out(u);
  }
  unknown_.clear();
}

void EngineImpl::propagate() {
  for (std::size_t s = 0; s < gain_.size(); ++s) {
    // An aggregate's contributors are all of lower strata, so final by now.
    if (!aggregates_.empty()) refresh_aggregates(static_cast<int>(s));
    gain_phase(static_cast<int>(s));
    loss_phase(static_cast<int>(s));
  }
}

ChangeSet EngineImpl::finish_operation() {
  ChangeSet changes;
  // Most touched facts change label (a relabelling that ends where it began is the exception),
  // so reserving for all of them is close to exact and costs no counting pass.
  if (!touched_.empty()) changes.reserve(touched_.size(), touched_.size() * 4);
  for (FactId f : touched_) {
    Node& n = node(f);
    n.touched = false;
    // The engine's own facts (`__some:...`) are not part of the public state.
    if (n.label != n.label_before && !pred(n.predicate).internal) {
      changes.add(f, n.label == Label::kIn, n.predicate, args(f));
    }
  }
  touched_.clear();
  return changes;
}

}  // namespace scenekb::engine::internal
