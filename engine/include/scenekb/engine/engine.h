// scenekb::engine::Engine: a forward-chaining rule engine with justification-based truth
// maintenance. It knows nothing about any domain; rules and built-ins give it one.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scenekb/engine/atom.h"
#include "scenekb/engine/builtins.h"
#include "scenekb/engine/change_set.h"
#include "scenekb/engine/dependency_graph.h"
#include "scenekb/engine/errors.h"
#include "scenekb/engine/explanation.h"
#include "scenekb/engine/id.h"
#include "scenekb/engine/option_problems.h"
#include "scenekb/engine/plan_description.h"
#include "scenekb/engine/rule.h"
#include "scenekb/engine/term.h"

namespace scenekb::engine {

namespace internal {
class EngineImpl;
struct UpdateMatch;
}  // namespace internal

/// Where a premise came from; shown by `explain`.
struct Provenance {
  Provenance() = default;
  // Not explicit, so that `{"linemod", 2.5}` reads as a provenance.
  Provenance(std::string source, std::optional<double> time = std::nullopt,  // NOLINT
             std::shared_ptr<const internal::UpdateMatch> update = nullptr)
      : source(std::move(source)), time(time), update(std::move(update)) {}

  std::string source;  // e.g. "linemod", "update seen_raises_confidence", "user"
  std::optional<double> time;
  /// Set by the engine for a premise an update made (then `source` is empty): the match that
  /// made it, which `explain` shows as an UpdateRecord.
  std::shared_ptr<const internal::UpdateMatch> update;
};

/// Several premise changes applied as one step: one propagation, one ChangeSet.
class Batch {
 public:
  Batch& assert_fact(Atom atom, Provenance provenance = {});
  Batch& retract_fact(Atom atom);

  struct Op {
    bool assert_it;
    Atom atom;
    Provenance provenance;
  };
  /// Room for `n` operations, for a caller that knows how many it will add.
  void reserve(std::size_t n) { ops_.reserve(n); }
  [[nodiscard]] const std::vector<Op>& ops() const { return ops_; }
  [[nodiscard]] bool empty() const { return ops_.empty(); }

 private:
  std::vector<Op> ops_;
};

struct EngineOptions {
  /// Facts that went OUT and are no longer referenced are reclaimed in a sweep once there are
  /// more of them than this plus the number of live facts (amortised O(1) per fact).
  std::size_t garbage_slack = 4096;
  /// `why_not` records at most this many failed candidates per rule.
  std::size_t why_not_limit = 16;
  /// At most this many runtime issues (built-in failures) are kept; later ones are counted.
  std::size_t runtime_issue_limit = 256;
  /// A join over a predicate with at least this many IN facts scans an ordered index range
  /// when a test bounds the argument (`abs(?xa - ?xb) < 0.05`); smaller ones are scanned
  /// whole, which is faster. 0 always uses ranges (tests use it to check both paths agree).
  std::size_t range_scan_min_facts = 8;
  /// Join order follows the KB's sizes: the rules that read a predicate are planned again
  /// when its IN facts have doubled or halved since their plans were made, once it has more
  /// than this many. Plans change the order in which matches are found, never which are
  /// found. 0 replans from the first fact (tests use it so that small KBs replan too).
  std::size_t replan_min_facts = 64;
  /// At most this many facts may be IN at once. An operation that would go past it (a
  /// runaway rule, a huge batch) throws ResourceLimitError and is undone. The default keeps
  /// a full engine to a few gigabytes.
  std::size_t max_facts = 10'000'000;
  /// At most this many justifications may be recorded at once; as max_facts.
  std::size_t max_justifications = 25'000'000;
  /// `explain` follows support at most this many steps deep; a deeper step is shown as
  /// truncated, and explaining that fact continues from there.
  std::size_t explain_depth = 64;
  /// ... and shows at most this many reasons of one step (an aggregate over a thousand
  /// solutions): the rest are counted, and explaining the step's fact with a larger width
  /// shows them.
  std::size_t explain_width = 16;
  /// ... in about this many lines (a screen): every reason of a step gets its line before any
  /// is explained further, and the steps past the budget are shown as not shown (explaining
  /// one of them goes on from there).
  std::size_t explain_lines = 40;
  /// `why_not` examines at most this many candidate facts per rule before it stops and says
  /// that it stopped (a wide join has more combinations than anyone could read).
  std::size_t why_not_budget = 100'000;
  /// The clock: an event fired with a time (Provenance::time) first sets the functional
  /// premise `clock(t)` (`now(12.5)`), in the same operation, so rules and updates can read
  /// the current time (`now(?t), ?t - ?seen > 2.0`). Time never goes backwards: firing an
  /// earlier time throws EngineError. Empty: no clock.
  std::string clock = "now";
  /// Engine::history keeps, for each symbol, the latest this many update matches whose
  /// actions made or removed a fact with that symbol as its first argument. 0: no history;
  /// at most kMaxHistoryLength. Memory grows with the records kept, not with this bound.
  std::size_t history_length = 32;
  static constexpr std::size_t kMaxHistoryLength = 1'000'000;
  /// At most this many symbols keep a history: when a new one needs room, the symbol whose
  /// history was written longest ago loses its (an object forgotten long ago, typically), so
  /// that a robot running for days keeps the history of its scene, not of every object it
  /// ever saw. 0: no history.
  std::size_t history_symbols = 4096;

  /// Every option out of range, by name (option_problems.h): a limit of 0 facts,
  /// justifications, explanation depth or why-not budget, a history longer than
  /// kMaxHistoryLength, a clock that cannot name a predicate.
  [[nodiscard]] OptionProblems validate() const;
};

/// Counters per derivation rule, for profiling and for tests that check what was evaluated.
struct RuleStats {
  std::uint64_t activations = 0;    // times the rule was matched against a new fact
  std::uint64_t candidates = 0;     // facts examined by its joins
  std::uint64_t derivations = 0;    // justifications recorded
  std::uint64_t test_failures = 0;  // tests that raised an error (counted as false)
  std::uint64_t plans = 0;          // times its join order was chosen: once when it was added,
                                    // again each time a predicate it reads doubled or halved
};

/// A built-in failure met while matching, e.g. `sqrt` of a negative number.
struct RuntimeIssue {
  std::string rule;
  SourceLocation location;
  std::string message;
};

/// One recorded derivation.
struct JustificationInfo {
  RuleId rule;
  FactId head;
  std::vector<FactId> in;   // facts that must be IN
  std::vector<FactId> out;  // facts that must be OUT (negated conditions)
  std::vector<Binding> bindings;
  bool valid = false;  // all of `in` IN and all of `out` OUT
};

/// One solution of `query`: variable name to value.
using Solution = std::map<std::string, Term>;

/// The engine. Premises are asserted and retracted from outside; derivation rules keep the
/// derived facts consistent with them (a fact is IN while it is a premise or one of its
/// justifications is valid); update rules, fired by events, change premises.
///
///     Engine engine;
///     engine.add_rule(RuleBuilder("covered").when("on", {any(), var("X")}).then("covered",
///     {var("X")})); engine.assert_fact(engine.parse_atom("on(b2, b1)"));
///     engine.holds(engine.parse_atom("covered(b1)"));  // true
///     ChangeSet cs = engine.retract_fact(engine.parse_atom("on(b2, b1)"));
///     // cs: on(b2, b1) OUT, covered(b1) OUT
///
/// Every mutating call returns the ChangeSet of that call. Rules are checked when added: a rule
/// set that recurses through negation throws StratificationError and leaves the engine as it was.
/// Not thread-safe; one engine per thread, or external locking.
///
/// Errors. Every call checks its arguments first and throws a subclass of EngineError:
/// ArityError, RuleError, StratificationError, ParseError, InvalidIdError (an id or atom this
/// engine did not issue, or one that names nothing any more; never undefined behaviour), and
/// plain EngineError for other misuse (a derived predicate asserted, a non-finite number, a
/// moved-from engine). Every mutating call is all-or-nothing: if it throws anything, during
/// the checks or in the middle of the change (ResourceLimitError, std::bad_alloc, an
/// exception from a user's built-in that is not a failure of it), the engine is as it was
/// before the call: the same premises with the same provenance, the same rules, the same IN
/// facts (a fact may then be supported by another of its valid justifications, and predicate
/// names the call declared stay declared). Should even that restoration fail, for want of
/// memory, every later call throws EngineError.
///
/// Premises and derivations never share a predicate: asserting a fact of a predicate that a
/// rule derives throws EngineError, and so does adding a rule that derives a predicate with
/// premises or that an update rule asserts.
class Engine {
 public:
  /// Predicates have at most this many arguments.
  static constexpr int kMaxArity = 64;
  /// Expressions (tests, lets, action values) nest at most this deep.
  static constexpr std::size_t kMaxExpressionDepth = 256;

  Engine();
  explicit Engine(EngineOptions options);
  ~Engine();
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // --- Vocabulary -------------------------------------------------------------------------

  [[nodiscard]] SymbolTable& symbols();
  [[nodiscard]] const SymbolTable& symbols() const;
  /// The symbol term for `name`, interned.
  Term symbol(std::string_view name);
  /// Declares `name/arity` or returns it if already declared. @throws ArityError if `name` was
  /// declared with another arity.
  PredicateId predicate(std::string_view name, int arity);
  [[nodiscard]] std::optional<PredicateId> find_predicate(std::string_view name) const;
  [[nodiscard]] const std::string& predicate_name(PredicateId predicate) const;
  [[nodiscard]] int arity(PredicateId predicate) const;
  /// Makes premises of `name` functional in their first `key_arity` arguments: asserting
  /// `pose(b1, 0.1, 0.2)` replaces a premise `pose(b1, ...)` in the same step.
  /// @throws ArityError, std::invalid_argument if key_arity is not in [0, arity).
  void declare_functional(std::string_view name, int arity, int key_arity);
  [[nodiscard]] Builtins& builtins();

  // --- Rules --------------------------------------------------------------------------------

  struct RuleAdded {
    RuleId id;
    ChangeSet changes;  // the rule is applied to the facts already present
  };
  /// @throws RuleError, ArityError, StratificationError; the engine is unchanged if it throws.
  RuleAdded add_rule(const Rule& rule);
  struct RulesAdded {
    std::vector<RuleId> ids;  // in the order given
    ChangeSet changes;
  };
  /// Adds several rules as one step: one stratification and one propagation for all of them,
  /// so a rule file of thousands of rules costs what its rules cost, not their square. All or
  /// nothing, like add_rule.
  RulesAdded add_rules(std::span<const Rule> rules);
  /// Removes the rule and every conclusion that only it supported.
  ChangeSet remove_rule(RuleId rule);
  [[nodiscard]] std::optional<RuleId> find_rule(std::string_view name) const;
  [[nodiscard]] const Rule& rule(RuleId rule) const;
  [[nodiscard]] std::vector<RuleId> rules() const;
  /// The stratum of each predicate (0 = reads no negation); predicates in a higher stratum are
  /// evaluated after those they negate.
  [[nodiscard]] int stratum(PredicateId predicate) const;

  /// @throws RuleError, ArityError.
  UpdateRuleId add_update_rule(const UpdateRule& rule);
  void remove_update_rule(UpdateRuleId rule);
  [[nodiscard]] const UpdateRule& update_rule(UpdateRuleId rule) const;

  // --- Premises and events ------------------------------------------------------------------

  /// @throws ArityError if the atom's arity does not match its predicate.
  ChangeSet assert_fact(const Atom& atom, Provenance provenance = {});
  ChangeSet retract_fact(const Atom& atom);
  /// Applies all operations in order to the premise set, then propagates once.
  ChangeSet apply(const Batch& batch);
  /// Fires the update rules triggered by `event`, as one operation: the event holds (as a
  /// premise) and the rules derive what follows from it; every update it triggers is matched
  /// against that state, all before any action; then the event goes (unless it was a premise
  /// already) and the actions are applied as one batch (later actions win where two assert
  /// different values for one functional key). The change set is the difference from before
  /// the event: facts that held only during it are not in it.
  ChangeSet fire(const Atom& event, const Provenance& provenance = {});
  /// Runs the updates that the facts going in or out in `changes` trigger (UpdateRule::On),
  /// as one operation, and returns what they changed. fire, assert_fact, retract_fact and
  /// apply do this themselves; rule changes (add_rule, add_rules, remove_rule) do not. This
  /// is for a caller that changed the rules in several steps (LiveRules) and wants their net
  /// change reacted to once, not each step's transient one.
  ChangeSet react(const ChangeSet& changes);
  /// The time of the latest event fired with a time, if any (see EngineOptions::clock).
  [[nodiscard]] std::optional<double> now() const;

  /// What `body` would change, without changing it. `body` calls this engine's operations
  /// (fire, apply, assert_fact, retract_fact, react) as it would for real, and may read the
  /// engine between them (holds, query, explain: the hypothetical state); afterwards the
  /// engine is as it was: the same IN facts, premise flags and provenance, the same
  /// justifications (recorded again where the body deleted them, perhaps in another order
  /// among a fact's justifications) with the same support, the same clock, update history
  /// and fresh-identifier counters. Returns the net change of the body's operations, which is
  /// what running them for real then changes (in an order of its own). A fresh identifier the
  /// body minted (`obj7`) stays interned, so that the change set can be formatted, and is
  /// minted again by the next real operation that needs one. The cost follows the facts the
  /// body touches, not the size of the KB: the body's operations cost what they would, and
  /// undoing them about as much again. Counters (stats) count the body's work too.
  /// Rules cannot change inside the body (add_rule and its kin throw EngineError), nor can a
  /// what-if nest. If `body` throws, the engine is put back and the exception goes on; a
  /// failed operation inside the body has already been undone as any failure is (so a fact
  /// may then keep another of its valid justifications as its support).
  ChangeSet what_if(const std::function<void(Engine&)>& body);

  // --- Reading the state ----------------------------------------------------------------------

  [[nodiscard]] std::optional<FactId> find(const Atom& atom) const;
  /// True if `atom` is IN.
  [[nodiscard]] bool holds(const Atom& atom) const;
  [[nodiscard]] bool is_in(FactId fact) const;
  [[nodiscard]] bool is_premise(FactId fact) const;
  /// @pre `fact` is live (returned since the last mutating call, or IN).
  [[nodiscard]] AtomView atom(FactId fact) const;
  /// Every IN fact, or every IN fact of one predicate.
  [[nodiscard]] std::vector<FactId> facts() const;
  [[nodiscard]] std::vector<FactId> facts(PredicateId predicate) const;
  [[nodiscard]] std::size_t fact_count() const;
  /// How much the engine holds, for a caller that watches a long run's memory.
  struct Holdings {
    std::size_t facts = 0;            // IN
    std::size_t stored_facts = 0;     // IN, and OUT ones still stored until the next sweep
    std::size_t justifications = 0;   // recorded
    std::size_t symbols = 0;          // interned: every name ever used
    std::size_t history_symbols = 0;  // with a history (at most EngineOptions::history_symbols)
    std::size_t history_records = 0;
  };
  [[nodiscard]] Holdings holdings() const;
  /// The justifications recorded for `fact` (valid or not).
  [[nodiscard]] std::vector<JustificationId> justifications(FactId fact) const;
  [[nodiscard]] JustificationInfo justification(JustificationId id) const;
  /// Solutions of a conjunction over the IN facts (negation and tests allowed).
  /// @throws RuleError, ArityError for a malformed query.
  [[nodiscard]] std::vector<Solution> query(const std::vector<Literal>& conditions) const;

  // --- Asking why -----------------------------------------------------------------------------

  /// The justification tree of an IN fact down to premises, with rule names, bindings and the
  /// values each test saw, at most EngineOptions::explain_depth steps deep.
  [[nodiscard]] Explanation explain(FactId fact) const;

  /// How each rule (from each of its positive conditions) and each update is evaluated now:
  /// join order, indexes, bands and grids, and why a scan of every fact has none. Plans
  /// follow the KB's sizes, so they may change as facts arrive.
  [[nodiscard]] std::vector<PlanDescription> describe_plans() const;
  /// The same, at most `max_depth` steps deep.
  [[nodiscard]] Explanation explain(FactId fact, std::size_t max_depth) const;
  /// For each rule whose head unifies with `atom`: the first condition that fails for each
  /// candidate binding, or that no candidate exists.
  [[nodiscard]] WhyNot why_not(const Atom& atom) const;
  [[nodiscard]] DependencyGraph dependency_graph() const;
  /// What happened to `symbol` ("obj3"): the latest update matches (at most
  /// EngineOptions::history_length) whose actions made or removed a fact with it as the
  /// first argument, oldest first. Empty for a symbol the engine does not know.
  [[nodiscard]] std::vector<UpdateRecord> history(std::string_view symbol) const;

  [[nodiscard]] const RuleStats& stats(RuleId rule) const;
  [[nodiscard]] const std::vector<RuntimeIssue>& runtime_issues() const;
  /// Issues met after runtime_issue_limit were kept: counted, not stored.
  [[nodiscard]] std::uint64_t runtime_issues_dropped() const;

  // --- Text -----------------------------------------------------------------------------------

  /// Parses a ground atom such as `on(b1, b2)`, `pose(b1, 0.1, -2, 3e-2)` or `label('a b')`,
  /// declaring the predicate if needed. @throws ParseError, ArityError.
  Atom parse_atom(std::string_view text);
  /// Parses a ground atom as parse_atom does, but declares and interns nothing: empty if its
  /// predicate or one of its symbols is unknown to this engine (then it names no fact). For
  /// questions (explain, why-not) that must not change what later fresh identifiers are.
  /// @throws ParseError, ArityError (a known predicate with another number of arguments).
  [[nodiscard]] std::optional<Atom> find_atom(std::string_view text) const;
  [[nodiscard]] std::string format(const Atom& atom) const;
  [[nodiscard]] std::string format(AtomView atom) const;

 private:
  /// The state. @throws EngineError if moved from or failed.
  internal::EngineImpl& impl() const;
  std::unique_ptr<internal::EngineImpl> impl_;
};

}  // namespace scenekb::engine
