// What-if: hypothetical operations run for real, then undone from a journal.
//
// The body's operations (fire, apply, ...) run as they always do. Before the first change of
// a fact's label, premise flag or support, the fact is saved (journal()). Undoing sets the
// saved premise flags back and propagates once, which brings every label back (labels are a
// function of the premises and the rules); the justifications deleted meanwhile are recorded
// again by that propagation, and each saved fact then gets its old support back, found by
// content, with its old level and order. So the cost is that of the facts the body touched,
// twice, never that of the knowledge base. What no journal can bring back is kept from
// changing instead: the store is not swept and plans are not remade while the body runs,
// and its update matches are not written to the history.
#include <algorithm>
#include <exception>

#include "engine_impl.h"
#include "store_inline.h"

namespace scenekb::engine::internal {

void EngineImpl::begin_what_if() {
  auto journal = std::make_unique<WhatIfJournal>();
  journal->now = now_;
  journal->fresh_counters = fresh_counters_;
  journal->runtime_issues = runtime_issues_.size();
  journal->runtime_issues_dropped = runtime_issues_dropped_;
  journal->drifted = drifted_.size();
  what_if_ = std::move(journal);
}

void EngineImpl::save_for_what_if(FactId f) {
  WhatIfJournal& j = *what_if_;
  Node& n = node(f);
  WhatIfJournal::Saved s;
  s.fact = f;
  s.was_in = n.label == Label::kIn;
  s.premise = n.premise;
  s.level = n.level;
  s.seq = n.seq;
  s.support = n.support;
  if (n.support.valid() && n.support != kPremiseSupport) {
    const Justification& support = just(n.support);
    s.support_generation = support.generation;
    s.support_rule = support.rule;
    s.antecedents_begin = static_cast<std::uint32_t>(j.antecedents.size());
    s.in_count = support.in_count;
    s.out_count = support.out_count;
    const auto in = in_list(support);
    const auto out = out_list(support);
    j.antecedents.insert(j.antecedents.end(), in.begin(), in.end());
    j.antecedents.insert(j.antecedents.end(), out.begin(), out.end());
  }
  if (n.premise && f.value() < provenance_.size()) s.provenance = provenance_[f.value()];
  j.saved.push_back(std::move(s));
  n.journaled = true;  // last: if saving threw, the fact is saved next time
}

ChangeSet EngineImpl::what_if_changes() const {
  ChangeSet changes;
  for (const WhatIfJournal::Saved& s : what_if_->saved) {
    const Node& n = node(s.fact);
    const bool is_in = n.label == Label::kIn;
    if (is_in != s.was_in && !pred(n.predicate).internal) {
      changes.add(s.fact, is_in, n.predicate, args(s.fact));
    }
  }
  return changes;
}

namespace {

// The justification of `f` with the saved support's content, or an invalid id.
JustificationId same_content(const EngineImpl& e, const WhatIfJournal& journal,
                             const WhatIfJournal::Saved& s,
                             const std::vector<JustificationId>& candidates) {
  const auto antecedents = std::span<const FactId>(journal.antecedents)
                               .subspan(s.antecedents_begin, s.in_count + s.out_count);
  for (JustificationId id : candidates) {
    const Justification& j = e.just(id);
    if (!j.alive || j.rule != s.support_rule || j.in_count != s.in_count ||
        j.out_count != s.out_count) {
      continue;
    }
    const auto in = e.in_list(j);
    const auto out = e.out_list(j);
    if (std::equal(in.begin(), in.end(), antecedents.begin()) &&
        std::equal(out.begin(), out.end(), antecedents.begin() + s.in_count)) {
      return id;
    }
  }
  return {};
}

}  // namespace

void EngineImpl::end_what_if() noexcept {
  if (!what_if_) return;
  try {
    // Premise flags back, one propagation: every label is as it was. The journal stays on
    // meanwhile: a fact the body left alone may lose its support now (it rested on one whose
    // support the body changed), and it is saved as it was, so it gets that support back.
    touched_.clear();
    for (std::size_t i = 0, n = what_if_->saved.size(); i < n; ++i) {
      set_premise(what_if_->saved[i].fact, what_if_->saved[i].premise);
    }
    undoing_what_if_ = true;
    propagate();
    undoing_what_if_ = false;
    for (FactId f : touched_) node(f).touched = false;
    touched_.clear();
    const std::unique_ptr<WhatIfJournal> journal = std::move(what_if_);  // journal() is off
    // Then what propagation does not decide: support, level, order, provenance.
    for (const WhatIfJournal::Saved& s : journal->saved) {
      Node& n = node(s.fact);
      n.journaled = false;
      if (s.fact.value() < provenance_.size()) {
        provenance_[s.fact.value()] = s.premise ? s.provenance : Provenance{};
      }
      if (!s.was_in || n.label != Label::kIn) continue;
      JustificationId support = s.support;
      if (support.valid() && support != kPremiseSupport &&
          !(just(support).alive && just(support).generation == s.support_generation &&
            just(support).head == s.fact)) {
        support = same_content(*this, *journal, s, n.justifications);
      }
      if (!support.valid()) continue;  // not found: the fact keeps the valid support it has
      n.support = support;
      n.level = s.level;
      n.seq = s.seq;
    }
    now_ = journal->now;
    fresh_counters_ = std::move(journal->fresh_counters);
    for (SymbolId id : journal->minted) symbols_.mark_provisional(id);
    runtime_issues_.resize(std::min(runtime_issues_.size(), journal->runtime_issues));
    runtime_issues_dropped_ = journal->runtime_issues_dropped;
    for (std::size_t i = journal->drifted; i < drifted_.size(); ++i) {
      if (drifted_[i].value() < predicates_.size()) pred(drifted_[i]).drifted = false;
    }
    drifted_.resize(std::min(drifted_.size(), journal->drifted));
  } catch (const std::exception& e) {
    undoing_what_if_ = false;
    what_if_.reset();
    failed_ = true;
    failure_ = std::string("undoing a what-if: ") + e.what();
  } catch (...) {
    undoing_what_if_ = false;
    what_if_.reset();
    failed_ = true;
    failure_ = "undoing a what-if: an exception of unknown type";
  }
}

void EngineImpl::refuse_in_what_if(const char* what) const {
  if (what_if_) {
    throw EngineError(std::string(what) +
                      " inside a what-if: a what-if previews changes of facts, not of rules");
  }
}

}  // namespace scenekb::engine::internal

namespace scenekb::engine {

ChangeSet Engine::what_if(const std::function<void(Engine&)>& body) {
  internal::EngineImpl& e = impl();
  if (e.what_if_) throw EngineError("what_if inside a what-if: a what-if does not nest");
  e.begin_what_if();
  ChangeSet changes;
  try {
    body(*this);
    changes = impl().what_if_changes();
  } catch (...) {
    e.end_what_if();
    throw;
  }
  e.end_what_if();
  e.check_usable();
  return changes;
}

}  // namespace scenekb::engine
