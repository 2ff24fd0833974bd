// Rules as plain data: what a C++ caller or a rule-file loader hands to the engine.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenekb/engine/expr.h"
#include "scenekb/engine/source_location.h"
#include "scenekb/engine/value.h"

namespace scenekb::engine {

/// One argument of a pattern: a variable, a constant, or a wildcard that matches anything and
/// binds nothing.
class PatternArg {
 public:
  enum class Kind { kVariable, kConstant, kWildcard };

  PatternArg(Constant c) : kind_(Kind::kConstant), constant_(std::move(c)) {}  // NOLINT
  PatternArg(int v) : PatternArg(Constant(v)) {}     // NOLINT(google-explicit-constructor)
  PatternArg(double v) : PatternArg(Constant(v)) {}  // NOLINT(google-explicit-constructor)
  static PatternArg variable(std::string name);
  static PatternArg wildcard();

  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] const std::string& variable_name() const { return name_; }
  [[nodiscard]] const Constant& constant_value() const { return constant_; }

 private:
  PatternArg(Kind kind, std::string name) : kind_(kind), constant_(0), name_(std::move(name)) {}
  Kind kind_;
  Constant constant_;
  std::string name_;
};

/// Shorthands for building rules in C++: `var("X")`, `sym("table")`, `any()`.
inline PatternArg var(std::string name) { return PatternArg::variable(std::move(name)); }
inline Constant sym(std::string name) { return Constant::symbol(std::move(name)); }
inline PatternArg any() { return PatternArg::wildcard(); }
inline Expr ev(std::string name) { return Expr::variable(std::move(name)); }

/// `predicate(args...)` with variables.
struct Pattern {
  std::string predicate;
  std::vector<PatternArg> args;
  SourceLocation location;
};

struct Aggregate;

/// One condition of a rule body.
///  - kPositive: a fact matching the pattern must be IN; binds the pattern's new variables.
///  - kNegated: negation as failure; no fact matching the pattern may be IN. Variables must be
///    bound by earlier conditions, except wildcards (`not on(_, X)`: nothing is on X).
///  - kTest: a boolean expression over bound variables (non-zero numbers are true).
///  - kAssign: binds `variable` to the value of `expr` (or, if already bound, tests equality).
///  - kAggregate: binds `variable` to an aggregate over the solutions of `aggregate->body`
///    (see Aggregate). Rules only; queries and update conditions cannot aggregate.
struct Literal {
  enum class Kind { kPositive, kNegated, kTest, kAssign, kAggregate };

  Kind kind = Kind::kPositive;
  Pattern pattern;                             // kPositive, kNegated
  Expr expr = Expr(0);                         // kTest, kAssign
  std::string variable;                        // kAssign, kAggregate
  std::shared_ptr<const Aggregate> aggregate;  // kAggregate
  SourceLocation location;
  /// kTest: the test as its author wrote it (`distance(?p, pose(?o).at) > 0.02`), which explain
  /// and why-not show; empty: `expr` as the engine holds it.
  std::string text;

  static Literal positive(Pattern p);
  static Literal negated(Pattern p);
  static Literal test(Expr e);
  static Literal assign(std::string variable, Expr e);
  static Literal aggregated(std::string variable, Aggregate a);
};

/// `?n = count(...)`, `?d = min(?dist | ...)`, `?o = argmin(?o, ?dist | ...)`: a value
/// computed over every solution of a conjunction, and truth-maintained like any conclusion
/// (a solution that appears, disappears or changes re-derives it).
///
/// The body's variables that the rest of the rule (its other conditions or its head) also
/// uses are the *group*: there is one result per combination of their values, and the body
/// must bind them itself (the aggregate then binds them for the rule, so a rule may rely on
/// it to enumerate the groups). The other variables are local. A solution is one distinct
/// combination of the values of every variable the body binds; the aggregate ranges over the
/// solutions of its group:
///  - kCount: how many there are (an integer);
///  - kSum: the sum of `value` over them (an integer if every value is one and the sum fits);
///  - kMin, kMax: the least or greatest `value` (numbers by value, symbols by spelling, every
///    number before every symbol);
///  - kArgMin, kArgMax: the `witness` of the solution with the least or greatest `value`;
///    ties go to the least witness, then to the least remaining values, so the choice never
///    depends on the order in which facts arrived.
/// A group with no solution has no result and the condition fails, except for a count or a
/// sum whose group the rule's other conditions bind (`block(B), N = count(on(_, B))`): that
/// group's result is 0.
/// Aggregates are stratified like negation: a rule may not aggregate over what it derives.
struct Aggregate {
  enum class Op { kCount, kSum, kMin, kMax, kArgMin, kArgMax };
  Op op = Op::kCount;
  std::optional<Expr> value;  // every op but kCount
  std::string witness;        // kArgMin, kArgMax: a variable the body binds
  std::vector<Literal> body;  // patterns, negations, tests and lets; no aggregate
};

/// The operation's name as the rule language writes it: "count", "argmin", ...
const char* aggregate_name(Aggregate::Op op);

/// A derivation rule: `head :- body`. Its conclusions are truth-maintained (i-support): they
/// hold exactly while some derivation of them is valid. Body order is the author's; the engine
/// plans its own join order and evaluates each test as soon as its variables are bound.
struct Rule {
  std::string name;
  std::vector<Literal> body;
  Pattern head;
  SourceLocation location;
};

/// One effect of an update rule. kAssert makes a premise (for a functional predicate this
/// replaces the premise with the same key); kRetract removes every premise matching the
/// arguments, where a missing argument (std::nullopt) is a wildcard.
struct Action {
  enum class Kind { kAssert, kRetract };
  Kind kind = Kind::kAssert;
  std::string predicate;
  std::vector<std::optional<Expr>> args;
  SourceLocation location;
  /// For the assert of an attribute's new value computed from its old one (`+= 10`, a clamp):
  /// the variable that holds the old value. When several matches of one event change the same
  /// attribute of the same key, each such change applies to the value the one before it left,
  /// in the order the updates are written (two `+= 10` add 20); a change without it (`= 50`)
  /// replaces the value. Empty: not relative.
  std::string previous;
};

/// An event-triggered update rule (o-support). When an event matching `trigger` is fired, the
/// conditions are matched against the facts that are IN during the event (the event itself and
/// what rules derive from it included: see Engine::fire), and for every match the actions
/// change premises. Their effects persist until changed, unlike a derivation's.
///
/// `otherwise` are alternatives, tried in order for an event whose match of `conditions` found
/// nothing: the first alternative whose conditions match fires (for each of its matches), and
/// the rest are not tried. "An in-scene match, else a remembered one, else a new object" is
/// one update with two alternatives. Every alternative sees the same state as the first.
///
/// `fresh` gives each match new identifiers before the actions run: `variable` is bound to a
/// symbol `prefix` + a number (`obj7`) that no fact, rule or earlier fresh identifier of the
/// engine has used, so two matches of one event get two identifiers. The numbers count up
/// per prefix over the engine's life, so the same history gives the same identifiers.
struct FreshId {
  std::string variable;
  std::string prefix;
};

struct UpdateAlternative {
  std::vector<Literal> conditions;
  std::vector<Action> actions;
  SourceLocation location;
  std::vector<FreshId> fresh;
};

struct UpdateRule {
  /// What triggers it: an event fired (Engine::fire), or a fact matching `trigger` going IN
  /// or OUT as the net result of an operation (fire, assert, retract, apply). Updates
  /// triggered by a change are matched after the operation's own changes and applied as one
  /// more step of it; the changes they make trigger nothing, so they cannot loop.
  enum class On { kEvent, kIn, kOut };
  std::string name;
  On on = On::kEvent;
  Pattern trigger;
  std::vector<Literal> conditions;
  std::vector<Action> actions;
  std::vector<UpdateAlternative> otherwise;
  SourceLocation location;
  std::vector<FreshId> fresh;
};

/// Builds a Rule step by step:
///
///     Rule r = RuleBuilder("stable_on")
///                  .when("on", {var("X"), var("Y")})
///                  .when("stable", {var("Y")})
///                  .then("stable", {var("X")});
class RuleBuilder {
 public:
  explicit RuleBuilder(std::string name);
  RuleBuilder& when(std::string predicate, std::vector<PatternArg> args);
  RuleBuilder& unless(std::string predicate, std::vector<PatternArg> args);
  RuleBuilder& test(Expr e);
  RuleBuilder& let(std::string variable, Expr e);
  /// `variable` = the aggregate (see Aggregate).
  RuleBuilder& aggregate(std::string variable, Aggregate a);
  RuleBuilder& at(SourceLocation location);
  /// Finishes the rule with its head.
  Rule then(std::string predicate, std::vector<PatternArg> args);

 private:
  Rule rule_;
};

/// Builds an UpdateRule:
///
///     UpdateRule u = UpdateRuleBuilder("seen_raises_confidence")
///                        .on("seen", {var("O")})
///                        .when("confidence", {var("O"), var("C")})
///                        .assert_fact("confidence", {ev("O"), Expr::call("min", {100, ev("C") +
///                        10})}) .build();
class UpdateRuleBuilder {
 public:
  explicit UpdateRuleBuilder(std::string name);
  UpdateRuleBuilder& on(std::string event, std::vector<PatternArg> args);
  /// Triggered by a fact matching the pattern going IN (UpdateRule::On::kIn).
  UpdateRuleBuilder& on_in(std::string predicate, std::vector<PatternArg> args);
  /// Triggered by a fact matching the pattern going OUT.
  UpdateRuleBuilder& on_out(std::string predicate, std::vector<PatternArg> args);
  UpdateRuleBuilder& when(std::string predicate, std::vector<PatternArg> args);
  UpdateRuleBuilder& unless(std::string predicate, std::vector<PatternArg> args);
  UpdateRuleBuilder& test(Expr e);
  UpdateRuleBuilder& let(std::string variable, Expr e);
  UpdateRuleBuilder& assert_fact(std::string predicate, std::vector<Expr> args);
  /// Retracts every premise matching; std::nullopt arguments match anything.
  UpdateRuleBuilder& retract_fact(std::string predicate, std::vector<std::optional<Expr>> args);
  /// Binds `variable` to a fresh identifier `prefix`N for each match (see FreshId).
  UpdateRuleBuilder& fresh(std::string variable, std::string prefix);
  UpdateRuleBuilder& at(SourceLocation location);
  [[nodiscard]] UpdateRule build() const { return rule_; }

 private:
  UpdateRule rule_;
};

}  // namespace scenekb::engine
