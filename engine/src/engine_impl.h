// The engine's internal state and the operations the public facade is built from. Split over
// several .cpp files by concern: store.cpp (facts, justifications, indexes), compile.cpp (rules
// to plans), stratify.cpp, match.cpp (joins), propagate.cpp (truth maintenance), updates.cpp,
// explain.cpp, why_not.cpp, dependency_graph.cpp.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "atom_table.h"
#include "compiled_rule.h"
#include "grid_cells.h"
#include "range_index.h"
#include "scenekb/engine/engine.h"
#include "slot_arena.h"
#include "update_history.h"
#include "what_if.h"

namespace scenekb::engine::internal {

enum class Label : std::uint8_t { kOut, kIn, kUnknown };

/// The `support` of an IN premise.
inline constexpr JustificationId kPremiseSupport{JustificationId::kInvalid - 1};

/// A reference from a fact to a justification that mentions it. Justification slots are
/// reused, so the generation tells a live reference from a stale one; stale references are
/// dropped lazily when a list is walked or grows.
struct JustRef {
  JustificationId id;
  std::uint32_t generation;
};

struct Node {
  PredicateId predicate;
  std::uint32_t args_begin = 0;
  Label label = Label::kOut;
  Label label_before = Label::kOut;  // label at the start of the current operation
  bool premise = false;
  bool alive = true;
  bool touched = false;
  bool journaled = false;  // saved by the current what-if (WhatIfJournal)
  std::uint64_t seq = 0;   // when it last became IN; orders semi-naive joins
  // Height of the support tree: 0 for premises, else 1 + the highest level of the support's
  // in-list. Support only ever points to lower levels, so it is acyclic (well-founded).
  std::uint32_t level = 0;
  JustificationId support;  // invalid, kPremiseSupport, or the well-founded justification
  std::vector<JustificationId> justifications;  // of this fact
  std::vector<JustRef> consumers_in;            // justifications with this fact in their in-list
  std::vector<JustRef> consumers_out;           // ... in their out-list
  std::uint32_t out_refs = 0;                   // live entries of consumers_out
  // Where the fact sits in its predicate's lists of IN facts (kNotListed while OUT): position
  // in `in_facts`, and in each argument index's bucket.
  std::uint32_t listed_at = kNotListed;
  struct BucketSlot {
    std::vector<FactId>* bucket;  // map values are stable; a bucket holding a fact is not swept
    std::uint32_t pos;
  };
  std::vector<BucketSlot> buckets;
  static constexpr std::uint32_t kNotListed = ~0U;

  /// A fresh node that keeps the lists' capacity, so a recycled slot does not allocate again
  /// as its new fact gains consumers.
  void recycle() {
    auto keep = [](auto& list) {
      auto kept = std::move(list);
      kept.clear();
      return kept;
    };
    Node fresh;
    fresh.justifications = keep(justifications);
    fresh.consumers_in = keep(consumers_in);
    fresh.consumers_out = keep(consumers_out);
    fresh.buckets = keep(buckets);
    *this = std::move(fresh);
  }
};

/// The lists live in the engine's arenas (EngineImpl::in_list, out_list, bindings). A slot
/// keeps its runs when it is freed, and justifications come in few shapes (one per rule), so
/// recording one in a recycled slot is a plain copy: no allocation, no free-list traffic.
struct Justification {
  RuleId rule;
  FactId head;
  std::uint32_t generation = 0;
  bool alive = false;
  std::uint16_t in_count = 0;
  std::uint16_t out_count = 0;
  std::uint32_t antecedents = 0;  // in-list then out-list, in EngineImpl::just_facts_
  std::uint32_t antecedent_capacity = 0;
  std::uint32_t bindings = 0;  // slot values, in EngineImpl::just_terms_
  std::uint32_t binding_count = 0;
  std::uint32_t binding_capacity = 0;
};

/// A hash index over some argument positions of one predicate's IN facts. Buckets are keyed by
/// the hash of the indexed arguments only; joins check every argument, so collisions cost
/// time, not correctness. With `grid`, the key is instead the cell of two numeric arguments
/// (grid_cells.h), and `mask` is 0: no equality lookup finds it.
struct ArgIndex {
  std::uint64_t mask = 0;  // bit i: argument i is part of the key (arity <= 64)
  std::optional<GridCells> grid;
  std::unordered_map<std::uint64_t, std::vector<FactId>> buckets;
};

struct Trigger {
  RuleId rule;
  int position;  // positive pattern number
};

struct PredicateData {
  std::string name;
  int arity = 0;
  int functional_key = -1;  // >= 0: premises are functional in the first `functional_key` args
  int functional_index = -1;
  int stratum = 0;
  bool internal = false;             // made by the engine (`__some:...`): never seen from outside
  int aggregate_of = -1;             // >= 0: the contributors of aggregates_[aggregate_of]
  std::uint32_t deriving_rules = 0;  // live rules (user or auxiliary) with this head
  std::uint32_t negated_by = 0;      // live rules that negate it
  std::size_t premises = 0;          // facts of it that are premises
  // The IN facts (and, during the loss step, UNKNOWN ones), in no particular order. Facts join
  // this list when they become IN and leave it, by swap-remove, when they become OUT, so
  // joins never wade through retracted facts.
  std::vector<FactId> in_facts;
  std::vector<ArgIndex> indexes;
  std::vector<RangeIndex> ranges;
  std::vector<Trigger> triggers;    // derivation rules with a positive pattern on it
  std::vector<int> trigger_strata;  // sorted distinct strata of those rules
  // The sizes the plans of `triggers` were made for (replan.cpp): outside them, the predicate
  // is `drifted` and those plans are made again at the start of the next operation.
  std::size_t replan_below = 0;
  std::size_t replan_above = 0;  // EngineOptions::replan_min_facts when declared
  bool drifted = false;
};

std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t value);
std::uint64_t hash_atom(PredicateId predicate, std::span<const Term> args);

/// "predicate 'on' has 2 argument(s), got 3": the one message for an atom of the wrong size.
ArityError arity_mismatch(const PredicateData& predicate, std::size_t given);

class EngineImpl {
 public:
  explicit EngineImpl(EngineOptions options) : options_(std::move(options)) {}

  // --- vocabulary (engine.cpp)
  /// Declares or finds `name/arity`; no name check (the engine's own predicates use it too).
  PredicateId predicate(std::string_view name, int arity);
  /// @throws InvalidIdError if `p` is not a predicate of this engine.
  const PredicateData& known_pred(PredicateId p) const;
  /// @throws InvalidIdError if `atom` does not belong to this engine (unknown or internal
  /// predicate, foreign symbol), ArityError for a wrong argument count, EngineError for a
  /// number that is not finite (no fact ever holds one: text and JSON could not write it).
  void check_atom(const Atom& atom) const;
  std::optional<PredicateId> find_predicate(std::string_view name) const;
  PredicateData& pred(PredicateId p) { return predicates_[p.value()]; }
  const PredicateData& pred(PredicateId p) const { return predicates_[p.value()]; }
  std::string format(PredicateId predicate, std::span<const Term> args) const;

  // --- store (store.cpp)
  Node& node(FactId f) { return nodes_[f.value()]; }
  const Node& node(FactId f) const { return nodes_[f.value()]; }
  std::span<const Term> args(FactId f) const {
    const Node& n = nodes_[f.value()];
    return terms_.view(n.args_begin, static_cast<std::size_t>(pred(n.predicate).arity));
  }
  /// The facts a justification needs IN, OUT, and its slot values.
  std::span<const FactId> in_list(const Justification& j) const {
    return just_facts_.view(j.antecedents, j.in_count);
  }
  std::span<const FactId> out_list(const Justification& j) const {
    return just_facts_.view(j.antecedents + j.in_count, j.out_count);
  }
  std::span<const Term> bindings(const Justification& j) const {
    return just_terms_.view(j.bindings, j.binding_count);
  }
  std::optional<FactId> find(PredicateId predicate, std::span<const Term> args) const;
  /// `find` with the atom's hash already computed (hash_atom).
  std::optional<FactId> find(PredicateId predicate, std::span<const Term> args,
                             std::uint64_t hash) const;
  FactId find_or_create(PredicateId predicate, std::span<const Term> args);
  /// Strong guarantee: if it throws, no index and no node is changed.
  int ensure_index(PredicateId predicate, std::uint64_t mask);
  int ensure_range(PredicateId predicate, const RangeKey& key);
  /// The grid index (an ArgIndex) with these cells, made if missing; as ensure_index.
  int ensure_grid(PredicateId predicate, const GridCells& cells);
  void list_fact(FactId f);
  void unlist_fact(FactId f);  // inline, in store_inline.h, like the next two
  void unlist_from_ranges(PredicateData& p, FactId f, std::span<const Term> args);
  const std::vector<FactId>* bucket(PredicateId predicate, int index, std::uint64_t key) const;
  static std::uint64_t index_key(std::span<const Term> args, std::uint64_t mask);
  /// The bucket of `index` a fact with `args` belongs in.
  static std::uint64_t bucket_key(const ArgIndex& index, std::span<const Term> args) {
    return index.grid ? index.grid->key(args) : index_key(args, index.mask);
  }
  int add_index(PredicateData& p, ArgIndex index);
  Justification& just(JustificationId j) { return justs_[j.value()]; }
  const Justification& just(JustificationId j) const { return justs_[j.value()]; }
  bool live(JustRef r) const {
    const Justification& j = justs_[r.id.value()];
    return j.alive && j.generation == r.generation;
  }
  JustificationId new_justification(RuleId rule, FactId head, std::span<const FactId> in,
                                    std::span<const FactId> out, std::span<const Term> bindings);
  void delete_justification(JustificationId id);
  bool justification_valid(JustificationId id) const;
  void maybe_collect_garbage();
  /// Room for `new_facts` more nodes, when a batch is big enough for that to matter.
  void reserve_for(std::size_t new_facts);
  void collect_garbage();
  std::size_t nodes_size() const { return nodes_.size(); }
  std::size_t justification_slots() const { return justs_.size(); }
  std::size_t live_nodes() const { return nodes_.size() - free_nodes_.size(); }

  // --- rules (compile.cpp, stratify.cpp)
  /// Compiles and adds `sources` as one step: one stratification, one propagation.
  std::vector<RuleId> add_rules(std::span<const Rule> sources, ChangeSet& changes);
  ChangeSet remove_rule(RuleId id);
  UpdateRuleId add_update_rule(const UpdateRule& source);
  /// One branch of an update: its conditions planned with the trigger's variables bound, and
  /// its actions.
  CompiledUpdate::Branch compile_branch(CompiledUpdate& u, const std::vector<Literal>& conditions,
                                        const std::vector<Action>& actions,
                                        const std::vector<FreshId>& fresh,
                                        const std::vector<std::string>& trigger_vars,
                                        const SourceLocation& loc);
  /// Recomputes predicate strata from the live rules. @throws StratificationError.
  void stratify();
  /// True if the rules from `first` on can be added with no stratification: every new
  /// dependency already points upwards (or level, for a positive one), perhaps after raising
  /// the stratum of a new head that nothing reads. False leaves every stratum as it was.
  bool strata_admit(std::size_t first);
  /// Recomputes the sorted strata of the rules that `only` (every predicate, if empty) trigger.
  void update_trigger_strata(std::span<const PredicateId> only);
  /// Recounts deriving_rules and negated_by from the live rules.
  void recount_rule_references();
  /// @throws RuleError if `rule` derives a predicate with premises or one an update asserts.
  void check_derivable(const CompiledRule& rule) const;
  /// @throws RuleError if `e` is deeper than Engine::kMaxExpressionDepth.
  static void check_expression_depth(const Expr& e, const SourceLocation& where);
  std::unordered_map<std::string, RuleId> rule_names_;  // live user rules
  std::vector<CompiledRule>& rules() { return rules_; }
  const std::vector<CompiledRule>& rules() const { return rules_; }
  const std::vector<CompiledUpdate>& updates() const { return updates_; }
  std::vector<CompiledUpdate>& updates() { return updates_; }
  Plan compile_query(const std::vector<Literal>& conditions, SlotMap& slots,
                     std::vector<Term>& constants);

  // --- aggregates (aggregates.cpp)
  std::vector<AggregateState> aggregates_;
  /// Points each live aggregate's contributor predicate at it (and no other predicate).
  void relink_aggregates();
  /// Recomputes the results of the aggregates of `stratum` whose contributors changed.
  void refresh_aggregates(int stratum);
  void refresh_aggregate(AggregateState& aggregate);
  /// A contributor went IN or OUT: its aggregate's group is recomputed before its stratum.
  void note_contributor(FactId f, const PredicateData& p) {
    if (p.aggregate_of >= 0) {
      aggregates_[static_cast<std::size_t>(p.aggregate_of)].changed.push_back(f);
    }
  }

  // --- matching (match.cpp)
  /// Runs a rule's delta plan for a fact that just became IN.
  void match_delta(RuleId id, int position, FactId delta);
  /// Runs a rule's full plan over all IN facts.
  void match_full(RuleId id);
  /// Query mode: calls `emit` with the slot values of every solution. `slots` holds
  /// pre-bound values on entry.
  void match_query(const Plan& plan, const std::vector<Term>& constants, std::vector<Term>& slots,
                   const std::function<void(const std::vector<Term>&)>& emit) const;

  // --- all-or-nothing operations (transaction.cpp)
  /// Runs `body`, a mutating operation. If it throws, `undo` puts back what it changed outside
  /// the truth-maintenance network (premise flags, rules) and rebuild() recomputes the
  /// network from the premises, so the engine is as before the call; then the exception goes
  /// on. If even that fails, the engine is marked failed and refuses every later call.
  template <class Body, class Undo>
  auto atomically(Body&& body, Undo&& undo) -> decltype(body());
  /// Drops every justification and label and derives everything again from the premises and
  /// the rules (facts keep their ids). Used only to recover from an exception.
  void rebuild();
  /// Premise flags changed by the current batch, oldest first, to put back on failure.
  std::vector<std::pair<FactId, bool>> premise_undo_;
  /// Puts the logged premise flags back, newest first (a fact changed twice ends with its
  /// first old flag).
  void undo_premises() {
    for (auto it = premise_undo_.rbegin(); it != premise_undo_.rend(); ++it) {
      node(it->first).premise = it->second;
    }
  }
  bool failed_ = false;
  std::string failure_;

  // --- what-if (what_if.cpp)
  /// Set while Engine::what_if runs its body: what every fact it touches was before.
  std::unique_ptr<WhatIfJournal> what_if_;
  /// While a what-if is undone: the limits are not checked (the engine returns to a state
  /// that was within them, and may pass them on the way, since gains come before losses).
  bool undoing_what_if_ = false;
  /// Saves `f` as it is, the first time the current what-if changes it. Called before every
  /// change of a fact's label, premise flag or support.
  void journal(FactId f) {
    if (what_if_ && !node(f).journaled) save_for_what_if(f);
  }
  void save_for_what_if(FactId f);
  void begin_what_if();
  /// The net change of the what-if so far: the journaled facts whose label differs now.
  [[nodiscard]] ChangeSet what_if_changes() const;
  /// Puts every journaled fact back as it was (labels, premise flags, provenance, support),
  /// and the clock, fresh counters, runtime issues and drifted plans; ends the what-if.
  void end_what_if() noexcept;
  /// @throws EngineError naming `what` if a what-if is running: rules do not change inside one.
  void refuse_in_what_if(const char* what) const;
  /// Claims the provisional symbols among `atom`'s arguments (SymbolTable::mark_provisional):
  /// a caller who names one means it.
  void claim_symbols(std::span<const Term> args) {
    for (const Term& t : args) {
      if (t.is_symbol()) symbols_.claim(t.as_symbol());
    }
  }
  /// @throws EngineError if an earlier failure could not be undone.
  void check_usable() const;
  /// @throws ResourceLimitError naming `limit`, with the rule that made the most
  /// justifications as the likely culprit.
  [[noreturn]] void limit_exceeded(const char* limit, std::size_t value) const;
  std::size_t listed_facts_ = 0;         // IN (and UNKNOWN) facts, against max_facts
  std::size_t live_justifications_ = 0;  // against max_justifications

  // --- truth maintenance (propagate.cpp)
  void begin_operation();
  /// The rules that read a predicate whose size drifted get new join plans (replan.cpp).
  void refresh_plans();
  void replan(CompiledRule& rule);
  void note_drift(PredicateId p) {
    PredicateData& data = pred(p);
    if (data.drifted) return;
    data.drifted = true;
    drifted_.push_back(p);  // never allocates: reserved for every predicate (predicate())
  }
  void set_premise(FactId f, bool premise);
  /// Called by matching for each new justification.
  void on_new_justification(JustificationId j);
  void propagate();
  ChangeSet finish_operation();
  void note_loss_candidate(FactId f);
  void note_gain_candidate(FactId f);
  /// Makes room in the per-stratum worklists for strata 0..stratum.
  void ensure_strata(int stratum);

  // --- state
  EngineOptions options_;
  mutable SymbolTable symbols_;  // interning a query's constants is logically const
  Builtins builtins_;
  std::vector<PredicateData> predicates_;
  std::unordered_map<std::string, PredicateId> predicate_ids_;
  std::vector<CompiledRule> rules_;
  std::vector<CompiledUpdate> updates_;
  /// Where each premise came from, by fact id (empty for facts without one). A vector, not a
  /// map: a batch's new provenance is copied aside first and swapped in once the batch has
  /// succeeded, which cannot throw, so a failed batch leaves every provenance as it was.
  std::vector<Provenance> provenance_;
  [[nodiscard]] const Provenance* provenance_of(FactId f) const {
    if (f.value() >= provenance_.size()) return nullptr;
    const Provenance& p = provenance_[f.value()];
    return p.source.empty() && !p.time && !p.update ? nullptr : &p;
  }
  /// The updates triggered by facts going IN or OUT in `changes` (UpdateRule::On), applied as
  /// one more step of the current operation, their provenance staged after the `staged` ones
  /// (`staged` is updated). Returns that step's own change set (empty if nothing was
  /// triggered); their matches are added to `matches`.
  ChangeSet run_change_updates(const ChangeSet& changes, std::size_t& staged,
                               std::optional<double> time,
                               std::vector<std::shared_ptr<const UpdateMatch>>& matches);
  /// The change-triggered step of an operation whose own step changed `changes`: runs it
  /// (run_change_updates) and makes `changes` the net change of both.
  void add_change_updates(ChangeSet& changes, std::size_t& staged, std::optional<double> time,
                          std::vector<std::shared_ptr<const UpdateMatch>>& matches);
  /// The end of a successful operation: makes room for the matches in the history (this may
  /// throw, and changes nothing anyone can read), then swaps the staged provenance in and
  /// records the matches (this cannot throw).
  void commit(std::size_t provenance_count,
              const std::vector<std::shared_ptr<const UpdateMatch>>& matches);
  /// What update matches did, per symbol (Engine::history).
  UpdateHistory history_{options_.history_length, options_.history_symbols};
  /// A symbol `prefix`N never interned before, N counting up per prefix (FreshId).
  SymbolId fresh_symbol(const std::string& prefix);
  std::unordered_map<std::string, std::uint64_t> fresh_counters_;
  std::vector<RuntimeIssue> runtime_issues_;
  std::uint64_t runtime_issues_dropped_ = 0;
  void record_runtime_issue(const CompiledRule& rule, std::uint32_t literal, std::string message);
  /// Keeps `issue` unless runtime_issue_limit are kept already; then only counts it.
  void record_issue(RuntimeIssue issue);
  std::vector<Term> scratch_atom_;  // matching builds head and negated atoms here
  // --- premises (premises.cpp)
  /// Engine::apply after its checks: premise changes in order, functional replacement,
  /// one propagation.
  ChangeSet apply_batch(const Batch& batch);
  /// The premise changes of `batch`, inside the current operation, with their provenance
  /// copied aside after the `staged` ones already there; returns how many are staged now.
  std::size_t stage_batch(const Batch& batch, std::size_t staged = 0);
  /// The time of the latest event fired with one (EngineOptions::clock).
  std::optional<double> now_;
  /// Swaps the staged provenance in, once the operation has succeeded. Cannot throw.
  void commit_provenance(std::size_t provenance_count);
  /// Sets the premise flag, remembering the old one in premise_undo_.
  void change_premise(FactId f, bool premise);
  /// `f` is asserted as a premise of a functional predicate: retract the premise with the same
  /// key, whether it is IN already or was asserted earlier in this batch.
  void replace_same_key(FactId f, const PredicateData& p);
  /// @throws EngineError if `predicate` is derived by a rule (premises and derivations never
  /// share a predicate) or internal.
  void check_premise_predicate(PredicateId predicate) const;
  // A batch's functional premises, to find one with the same key: a list while the batch is
  // small, a hash multimap from the key's hash once it is not (then each lookup is O(1)).
  std::vector<FactId> batch_functional_;
  std::unordered_multimap<std::uint64_t, FactId> batch_functional_index_;
  std::vector<FactId> batch_provenance_fact_;  // parallel to batch_provenance_
  std::vector<Provenance> batch_provenance_;   // the batch's provenance, swapped in at the end
  /// Matching's copy of the band it walks at plan step `k` (matching never nests).
  std::vector<FactId>& band_scratch(std::size_t k) {
    if (scratch_bands_.size() <= k) scratch_bands_.resize(k + 1);
    return scratch_bands_[k];
  }
  /// Matching's list of the grid buckets it is about to walk (used before recursing only).
  std::vector<const std::vector<FactId>*>& grid_scratch() { return scratch_grid_; }

 private:
  std::vector<Node> nodes_;
  SlotArena<Term> terms_;         // facts' arguments
  SlotArena<Term> just_terms_;    // justifications' bindings (rebuild() drops them all at once)
  SlotArena<FactId> just_facts_;  // justifications' in- and out-lists
  std::vector<FactId> free_nodes_;
  AtomTable atom_table_;
  std::vector<Justification> justs_;
  std::vector<JustificationId> free_justs_;
  std::size_t garbage_candidates_ = 0;

  // Propagation state (propagate.cpp).
  std::uint64_t seq_ = 0;
  std::vector<FactId> touched_;
  std::vector<std::vector<FactId>> gain_;  // per stratum
  std::vector<std::vector<FactId>> loss_;  // per stratum
  struct Pending {
    FactId fact;
    std::uint64_t seq;
  };
  std::vector<std::vector<Pending>> deltas_;  // per stratum: facts to match rules of it against
  std::vector<FactId> unknown_;
  std::vector<FactId> retry_;  // UNKNOWN facts that had a valid justification of too high level
  std::vector<std::vector<FactId>> scratch_bands_;
  std::vector<const std::vector<FactId>*> scratch_grid_;
  std::vector<Term> scratch_slots_;  // match_delta's bindings, reused
  std::vector<Term> scratch_stack_;
  std::vector<FactId> scratch_in_;
  std::vector<FactId> scratch_out_;
  std::vector<FactId> work_;
  std::vector<FactId> doomed_;  // make_out's worklist: facts with no justification left
  bool in_gain_phase_ = false;
  std::vector<PredicateId> drifted_;  // predicates whose plans are stale (replan.cpp)
  void touch(FactId f);
  void make_in(FactId f, JustificationId support);
  void make_out(FactId f);
  void gain_phase(int stratum);
  void loss_phase(int stratum);
  bool has_valid_support(const Node& n) const;
  /// A valid justification of `f` (or kPremiseSupport) whose in-list levels are all below
  /// `below`; invalid if there is none. Sets *level to the level the fact would have.
  /// *any_valid (if given) tells whether some justification was valid, whatever its level.
  JustificationId find_support(FactId f, std::uint32_t below, std::uint32_t* level,
                               bool* any_valid = nullptr) const;
  void lose_support(FactId f);
};

}  // namespace scenekb::engine::internal
