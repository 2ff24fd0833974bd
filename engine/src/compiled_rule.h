// Rules after compilation: slots instead of variable names, join plans with the engine's own
// order, tests as bytecode.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bands.h"
#include "program.h"
#include "scenekb/engine/engine.h"
#include "shaped_test.h"

namespace scenekb::engine::internal {

/// What to do with one argument position of a pattern when a fact is matched against it.
struct ArgOp {
  enum class Kind : std::uint8_t {
    kBind,        // store the fact's argument in slot `value`
    kCheckSlot,   // the argument must equal slot `value`
    kCheckConst,  // the argument must equal constant `value`
    kSkip         // wildcard
  };
  Kind kind = Kind::kSkip;
  std::uint32_t value = 0;
};

/// One bound of a band: a program over variables bound before the scan, and the same without
/// the stack machine when it is a linear form.
struct BandBound {
  Program program;
  std::optional<LinearForm> linear;
  Program magnitude;  // without `linear`: what the bound adds (bands.h), for its margin
};

/// Bounds on a key of a scanned pattern (one argument, or a linear form of several), implied
/// by tests that follow the scan; the scan may then walk an ordered index range instead of
/// every fact. Bounds read only variables bound before the scan. The tests still run, so a
/// band only has to be conservative. Several bounds on one side (two tests) are all applied.
struct Band {
  int range = -1;                    // the predicate's RangeIndex, which holds the key
  std::vector<BandBound> lower;      // the key is at least each of these
  std::vector<BandBound> upper;      // and at most each of these
  std::vector<std::uint32_t> tests;  // the body literals the bounds come from
};

struct Step {
  enum class Kind : std::uint8_t {
    kScan,      // join with the IN facts matching a positive pattern
    kTest,      // evaluate `program`; continue if true
    kAssign,    // evaluate `program` into `slot`
    kNegation,  // derive mode: record the ground atom in the out-list; query mode: require that
                // no IN fact matches
  };
  Kind kind = Kind::kScan;
  std::uint32_t literal = 0;  // index of the body literal this step evaluates
  PredicateId predicate;
  // kScan, kNegation: the predicate's argument index to probe; kScanAll (-1) scans every IN
  // fact; kProbeAtom: every argument is known, so the step looks the one atom up instead.
  int index = -1;
  static constexpr int kScanAll = -1;
  static constexpr int kProbeAtom = -2;
  std::vector<ArgOp> key;   // kScan: ops giving the index key, in argument order
  std::vector<ArgOp> args;  // kScan, kNegation: one op per argument
  int position = -1;        // kScan: positive-pattern number; kNegation: out-list number
  std::vector<Band> bands;  // kScan without a hash key: ranges it may scan instead
  // kScan whose bands bound two arguments over a constant width: the grid index (an ArgIndex
  // of the predicate) it may scan instead, and the bands giving its x and y bounds.
  int grid = -1;
  std::uint32_t grid_x_band = 0;
  std::uint32_t grid_y_band = 0;
  Program program;                   // kTest, kAssign
  std::optional<ShapedTest> shaped;  // kTest: a faster form of `program`, when it has one
  std::uint32_t slot = 0;            // kAssign
};

/// A join order. A delta plan starts from one fact matched at positive pattern
/// `delta_position`; a full plan starts from nothing (or from a trigger's bindings).
struct Plan {
  int delta_position = -1;
  std::vector<ArgOp> delta_args;
  std::vector<Step> steps;
  std::size_t stack_depth = 1;  // the most any step's programs need
};

/// A test with its top-level operands compiled separately, so `explain` can show what it saw.
struct TestTrace {
  std::uint32_t literal = 0;
  Program whole;
  std::vector<Program> operands;
};

/// Variables of a rule mapped to slots 0..n-1.
struct SlotMap {
  std::vector<std::string> names;
  int find(const std::string& name) const;
  std::uint32_t add(const std::string& name);
};

struct CompiledRule {
  RuleId id;
  Rule source;  // as written (auxiliary rules: generated)
  bool alive = true;
  bool auxiliary = false;
  RuleId parent;       // auxiliary rules: the user rule whose negation or aggregate they serve
  int aggregate = -1;  // >= 0: not matched; the head is aggregates_[aggregate]'s result
  PredicateId head;
  std::vector<ArgOp> head_args;  // kCheckSlot / kCheckConst
  std::vector<Term> constants;
  SlotMap slots;
  std::size_t derived_slots = 0;      // slots a justification binds; the rest serve why_not only
  std::vector<PredicateId> positive;  // predicate of each positive pattern
  std::vector<std::uint32_t> positive_literal;  // body literal of each positive pattern
  std::vector<std::uint32_t> negated_literal;   // body literal of each out-list entry
  std::vector<Plan> delta_plans;                // one per positive pattern
  // What making the delta plans again needs (replan.cpp): the body they were planned from
  // (negations rewritten) and its numbering.
  std::vector<Literal> derive_body;
  std::vector<int> positive_number;
  std::vector<int> negated_number;
  SourceLocation location;
  Plan full_plan;
  Plan why_not_plan;                // query mode, head variables pre-bound
  std::vector<ArgOp> why_not_head;  // unify the asked atom with the head
  std::vector<TestTrace> tests;
  RuleStats stats;
};

/// One aggregate condition of a rule, compiled into an auxiliary rule that derives its
/// solutions as facts of `contributors` (group values first, then the solution's other
/// values), and a result predicate `result` (group values, then the result) whose facts the
/// engine computes: see aggregates.cpp.
struct AggregateState {
  RuleId rule;  // the auxiliary rule whose justifications support the results
  std::shared_ptr<const Aggregate> source;
  std::string text;  // as written, for explain
  PredicateId contributors;
  PredicateId result;
  std::size_t group_arity = 0;
  int value_column = -1;             // of a contributor fact
  int witness_column = -1;           // kArgMin, kArgMax
  std::vector<std::string> columns;  // the variable of each contributor column
  int group_index = -1;         // index of `contributors` on the group columns (none if no group)
  int result_index = -1;        // index of `result` on them
  std::vector<FactId> changed;  // contributors that went IN or OUT since the last refresh
};

struct CompiledAction {
  Action::Kind kind = Action::Kind::kAssert;
  PredicateId predicate;
  std::vector<Program> args;   // one per argument
  std::vector<bool> wildcard;  // kRetract: argument matches anything
  int index = -1;              // kRetract with wildcards: index on the other arguments, if any
  int previous_slot = -1;      // kAssert of a relative attribute change: the old value's slot
};

struct AlternativeInfo;  // update_history.h

struct CompiledUpdate {
  UpdateRuleId id;
  UpdateRule source;
  bool alive = true;
  PredicateId trigger;
  std::vector<ArgOp> trigger_args;
  std::vector<Term> constants;
  SlotMap slots;
  /// The conditions and actions, then each alternative's (UpdateRule::otherwise).
  struct Branch {
    Plan plan;  // query mode
    std::vector<CompiledAction> actions;
    std::vector<std::pair<std::uint32_t, std::string>> fresh;  // slot, prefix
    std::vector<char> bound;                                   // by slot: given a value here
    std::shared_ptr<const AlternativeInfo> info;               // what its records show
  };
  std::vector<Branch> branches;
  /// The actions of branch `b` as written.
  [[nodiscard]] const std::vector<Action>& written_actions(std::size_t b) const {
    return b == 0 ? source.actions : source.otherwise[b - 1].actions;
  }
};

}  // namespace scenekb::engine::internal
