// The journal of a what-if (Engine::what_if): what each fact the hypothetical operations
// touch was before the first of them, so that the engine can be put back exactly, at a cost
// that follows what they touched, not the size of the knowledge base.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "scenekb/engine/engine.h"

namespace scenekb::engine::internal {

struct WhatIfJournal {
  /// One fact as it was. Its support is kept by content (rule, in-list, out-list), since a
  /// justification deleted during the what-if (one of its antecedents went OUT) is recorded
  /// again, under another id, when the antecedent comes back.
  struct Saved {
    FactId fact;
    bool was_in = false;
    bool premise = false;
    std::uint32_t level = 0;
    std::uint64_t seq = 0;
    JustificationId support;  // invalid, kPremiseSupport, or a justification
    std::uint32_t support_generation = 0;
    RuleId support_rule;
    std::uint32_t antecedents_begin = 0;  // in `antecedents`: the in-list, then the out-list
    std::uint16_t in_count = 0;
    std::uint16_t out_count = 0;
    Provenance provenance;  // of a premise
  };
  std::vector<Saved> saved;
  std::vector<FactId> antecedents;
  std::optional<double> now;
  std::unordered_map<std::string, std::uint64_t> fresh_counters;
  std::vector<SymbolId> minted;  // fresh symbols the what-if interned: provisional after it
  std::size_t runtime_issues = 0;
  std::uint64_t runtime_issues_dropped = 0;
  std::size_t drifted = 0;  // predicates already waiting to be replanned
};

}  // namespace scenekb::engine::internal
