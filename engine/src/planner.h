// The join planner: the order in which one conjunction (a rule's body, a query, an update's
// conditions) is evaluated, the indexes each scan uses and the bands and grids that bound it.
// Internal to the engine.
#pragma once

#include <string>
#include <vector>

#include "bands.h"
#include "compiled_rule.h"
#include "engine_impl.h"

namespace scenekb::engine::internal {

/// Plans one conjunction. Derive mode records negated atoms for the out-list (their variables
/// must all be bound); query mode checks negations against the facts that are IN now.
class Planner {
 public:
  Planner(EngineImpl& engine, const std::vector<Literal>& body, SlotMap& slots,
          std::vector<Term>& constants, bool derive, SourceLocation fallback,
          const std::vector<int>& positive_number, const std::vector<int>& negated_number)
      : engine_(engine),
        body_(body),
        slots_(slots),
        constants_(constants),
        derive_(derive),
        fallback_(std::move(fallback)),
        positive_number_(positive_number),
        negated_number_(negated_number) {}

  /// False for plans that run rarely (why_not, one-off queries): they use the indexes that
  /// exist and make none, since every index costs each IN and OUT of its predicate forever.
  bool create_indexes = true;

  /// `delta` is the literal the plan starts from (-1: none); `prebound` are bound on entry.
  Plan plan(int delta, const std::vector<std::string>& prebound);

  bool is_bound(const std::string& v) const;

 private:
  int bound_args(std::uint32_t literal) const;

  // The facts a scan of `literal` would walk, in the KB as it is now (join_cost.h).
  double scan_cost(std::uint32_t literal, const std::vector<std::uint32_t>& pending);

  // A full plan runs once, when its rule is added: a band with constant bounds (`?x < 0.001`
  // on the first scan) would save that one scan but make the predicate keep an ordered index
  // forever. Bands of joins (bounds that read variables) pay for themselves.
  bool pays(const BandSpec& spec) const;

  // Whether a scan of `p` with no known argument would get a band from a pending test
  // (add_bands, below, decides alike).
  bool would_band(const Pattern& p, const std::vector<std::uint32_t>& pending) const;

  std::uint32_t constant(const Constant& c);

  /// Ops for matching a fact against `p`; binds new variables. If `key` is given, fills it with
  /// the ops of the arguments known before the match and returns their mask in *key_mask.
  std::vector<ArgOp> pattern_ops(const Pattern& p, std::uint64_t* key_mask,
                                 std::vector<ArgOp>* key = nullptr);

  // How a step finds the facts matching a pattern whose known arguments are `mask`. A fully
  // known atom is looked up in the atom table, which every fact is in anyway: an index on all
  // arguments would cost a hash-map update each time a fact goes IN or OUT, for nothing.
  int index_for(PredicateId predicate, std::uint64_t mask, std::size_t arity);

  void emit_scan(std::uint32_t literal, Plan& plan, const std::vector<std::uint32_t>& pending);

  // For each variable this scan binds, the bounds that pending tests put on it.
  void add_bands(Step& step, const std::vector<std::uint32_t>& pending,
                 const std::vector<char>& bound_before);

  // A band of constant width (`?xa - r <= ?xb <= ?xa + r`: both bounds the same sum of
  // variables, constants apart) on each of two arguments makes a grid of cells half that
  // wide: a scan then visits 3x3 cells (up to 4x4) around the point, a few times the
  // rectangle's own facts, however large the KB. Plans that make no indexes use a grid on the
  // same arguments if one exists, whatever its cells.
  void add_grid(Step& step);

  int existing_grid(PredicateId predicate, const GridCells& cells) const;

  // Emits every test, assignment and negation whose variables are bound, until none is left
  // that can be.
  void emit_ready(std::vector<std::uint32_t>& others, Plan& plan);

  bool try_emit(std::uint32_t literal, Plan& plan);

  int existing_range(PredicateId predicate, const RangeKey& key) const;

  bool bound_elsewhere(const std::string& v, std::uint32_t except) const;

  PredicateId resolve(const Pattern& p, const SourceLocation& loc);

  EngineImpl& engine_;
  const std::vector<Literal>& body_;
  SlotMap& slots_;
  std::vector<Term>& constants_;
  bool derive_;
  // A copy: callers pass temporaries (a query has no location), which a reference would
  // outlive.
  SourceLocation fallback_;
  const std::vector<int>& positive_number_;
  const std::vector<int>& negated_number_;
  std::vector<char> bound_;
  int delta_ = -1;
};

}  // namespace scenekb::engine::internal
