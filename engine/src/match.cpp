// Executing join plans. Derive mode records a justification for every complete match; query
// mode reports the bindings of every solution.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "engine_impl.h"
#include "store_inline.h"

namespace scenekb::engine::internal {

namespace {

constexpr std::size_t kInlineArgs = 32;

template <bool kDerive>
class Matcher {
 public:
  Matcher(EngineImpl& engine, const Plan& plan, const std::vector<Term>& constants, Term* slots,
          std::vector<Term>& stack)
      : engine_(engine), plan_(plan), constants_(constants), slots_(slots), stack_(stack) {
    if (stack_.size() < plan.stack_depth) stack_.resize(plan.stack_depth);
  }

  // Derive mode.
  CompiledRule* rule = nullptr;
  std::vector<FactId> in;
  std::vector<FactId> out;
  int delta_position = -1;
  std::uint64_t seq_limit = std::numeric_limits<std::uint64_t>::max();
  // Query mode.
  const std::function<void(const std::vector<Term>&)>* emit = nullptr;
  std::vector<Term>* slot_vector = nullptr;

  bool match_args(std::span<const Term> args, const std::vector<ArgOp>& ops) {
    for (std::size_t i = 0; i < ops.size(); ++i) {
      const ArgOp& op = ops[i];
      switch (op.kind) {
        case ArgOp::Kind::kBind:
          slots_[op.value] = args[i];
          break;
        case ArgOp::Kind::kCheckSlot:
          if (!(args[i] == slots_[op.value])) return false;
          break;
        case ArgOp::Kind::kCheckConst:
          if (!(args[i] == constants_[op.value])) return false;
          break;
        case ArgOp::Kind::kSkip:
          break;
      }
    }
    return true;
  }

  Term value(const ArgOp& op) const {
    return op.kind == ArgOp::Kind::kCheckConst ? constants_[op.value] : slots_[op.value];
  }

  std::uint64_t key(const Step& s) const {
    std::uint64_t h = 0x51ED270B27A2C4D1ULL;  // as EngineImpl::index_key
    for (const ArgOp& op : s.key) h = hash_combine(h, value(op).hash());
    return h;
  }

  // Semi-naive ordering: a combination of facts is found once, from the fact that became IN
  // last, at the first pattern where it occurs.
  bool admissible(const Node& n, int position) const {
    if (delta_position < 0) return n.seq <= seq_limit;
    return position < delta_position ? n.seq < seq_limit : n.seq <= seq_limit;
  }

  void run(std::size_t k) {
    if (k == plan_.steps.size()) {
      leaf();
      return;
    }
    const Step& s = plan_.steps[k];
    switch (s.kind) {
      case Step::Kind::kScan: {
        if (s.index == Step::kProbeAtom) {
          if (auto f = probe(s)) candidate(s, k, *f);
          return;
        }
        if (!s.bands.empty() && scan_band(s, k)) return;
        const std::vector<FactId>* b = engine_.bucket(s.predicate, s.index, key(s));
        if (b == nullptr) return;
        // By position, not iterator: deeper levels may create facts and grow this bucket.
        for (std::size_t i = 0; i < b->size(); ++i) candidate(s, k, (*b)[i]);
        return;
      }
      case Step::Kind::kTest: {
        bool truth = false;
        if (s.shaped && s.shaped->evaluate(slots_, truth)) {
          if (truth) run(k + 1);
          return;
        }
        Term result;
        std::string error;
        if (!s.program.evaluate(slots_, stack_.data(), result, &error)) {
          fail_test(s, error);
          return;
        }
        if (is_true(result)) run(k + 1);
        return;
      }
      case Step::Kind::kAssign: {
        std::string error;
        if (!s.program.evaluate(slots_, stack_.data(), slots_[s.slot], &error)) {
          fail_test(s, error);
          return;
        }
        // No fact holds a non-finite number: it could not be written as text or JSON.
        if (slots_[s.slot].is_float() && !std::isfinite(slots_[s.slot].as_float())) {
          fail_test(s, "the value is not a finite number");
          return;
        }
        run(k + 1);
        return;
      }
      case Step::Kind::kNegation: {
        if constexpr (kDerive) {
          out[static_cast<std::size_t>(s.position)] =
              engine_.find_or_create(s.predicate, ground(s.args));
          run(k + 1);
        } else if (s.index == Step::kProbeAtom) {
          auto f = probe(s);
          if (!f || engine_.node(*f).label != Label::kIn) run(k + 1);
        } else {
          const std::vector<FactId>* b = engine_.bucket(s.predicate, s.index, key(s));
          if (b != nullptr) {
            for (FactId f : *b) {
              if (engine_.node(f).label == Label::kIn && match_args(engine_.args(f), s.args)) {
                return;
              }
            }
          }
          run(k + 1);
        }
        return;
      }
    }
  }

 private:
  void candidate(const Step& s, std::size_t k, FactId f) {
    const Node& n = engine_.node(f);
    if (n.label != Label::kIn) return;
    if constexpr (kDerive) {
      if (!admissible(n, s.position)) return;
      ++rule->stats.candidates;
    }
    if (!match_args(engine_.args(f), s.args)) return;
    if constexpr (kDerive) in[static_cast<std::size_t>(s.position)] = f;
    run(k + 1);
  }

  // Scans the narrowest band of `s` over its ordered index, if the predicate is big enough for
  // that to pay. Returns false (nothing scanned) to fall back to a full scan.
  bool scan_band(const Step& s, std::size_t k) {
    const PredicateData& p = engine_.pred(s.predicate);
    if (p.in_facts.size() < engine_.options_.range_scan_min_facts) return false;
    const RangeIndex* best = nullptr;
    RangeIndex::Band best_band;
    std::size_t best_count = 0;
    double grid_bounds[4] = {};  // x lower, x upper, y lower, y upper
    int grid_sides = 0;          // of the two grid bands, how many have finite bounds
    for (std::uint32_t b = 0; b < s.bands.size(); ++b) {
      const Band& band = s.bands[b];
      const RangeIndex& r = p.ranges[static_cast<std::size_t>(band.range)];
      // Widen: the band is computed differently from the test and must not lose a fact to
      // rounding. Both round relative to the size of the numbers they add (|-1e8 + 0.25| is
      // exactly 1e8 in doubles, yet 0.25 + 1e-8 differs from 0.25), not to the size of the
      // result, so the margin is relative to those, and to the largest key's (a computed key
      // rounds too). The tests filter exactly.
      double lower = -std::numeric_limits<double>::infinity();
      double upper = std::numeric_limits<double>::infinity();
      for (const BandBound& bound_of : band.lower) {
        double v = 0;
        double size = 0;
        // A bound that cannot be computed bounds nothing: the test will report the problem.
        if (!bound(bound_of, v, size)) continue;
        lower = std::max(lower, v - 1e-9 * std::max({1.0, size, r.key_size}));
      }
      for (const BandBound& bound_of : band.upper) {
        double v = 0;
        double size = 0;
        if (!bound(bound_of, v, size)) continue;
        upper = std::min(upper, v + 1e-9 * std::max({1.0, size, r.key_size}));
      }
      if (!std::isfinite(lower) && !std::isfinite(upper)) continue;
      if (s.grid >= 0 && (b == s.grid_x_band || b == s.grid_y_band)) {
        const int side = b == s.grid_x_band ? 0 : 2;
        grid_bounds[side] = lower;
        grid_bounds[side + 1] = upper;
        grid_sides += std::isfinite(lower) && std::isfinite(upper) ? 1 : 0;
      }
      const RangeIndex::Band candidate = r.band(lower, upper);
      const std::size_t n = r.count(candidate, best == nullptr ? SIZE_MAX : best_count);
      if (best == nullptr || n < best_count) {
        best = &r;
        best_band = candidate;
        best_count = n;
      }
    }
    if (grid_sides == 2 && scan_grid(s, k, grid_bounds, best == nullptr ? SIZE_MAX : best_count)) {
      return true;
    }
    if (best == nullptr) return false;
    if constexpr (kDerive) {
      // Deeper levels may make facts of this predicate IN, which inserts into the index being
      // walked; walk a copy. (Those facts are newer than this match: admissible() skips them.)
      std::vector<FactId>& band = engine_.band_scratch(k);
      band.clear();
      best->for_each(best_band, [&](FactId f) { band.push_back(f); });
      band.insert(band.end(), best->others.begin(), best->others.end());
      for (FactId f : band) candidate(s, k, f);
    } else {
      best->for_each(best_band, [&](FactId f) { candidate(s, k, f); });
      for (FactId f : best->others) candidate(s, k, f);
    }
    return true;
  }

  // Scans the cells of the step's grid that the rectangle `bounds` covers, and the facts with
  // no cell, if they hold fewer than `cap` facts (the best band's count). Returns false
  // (nothing scanned) otherwise.
  bool scan_grid(const Step& s, std::size_t k, const double (&bounds)[4], std::size_t cap) {
    const ArgIndex& grid = engine_.pred(s.predicate).indexes[static_cast<std::size_t>(s.grid)];
    const GridCells& cells = *grid.grid;
    std::int64_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
    if (!GridCells::cell(bounds[0], cells.x_size, i0) ||
        !GridCells::cell(bounds[1], cells.x_size, i1) ||
        !GridCells::cell(bounds[2], cells.y_size, j0) ||
        !GridCells::cell(bounds[3], cells.y_size, j1)) {
      return false;
    }
    // A rectangle far wider than the cells (bounds that are not the planned ones) would cost
    // more lookups than the band's walk.
    constexpr std::int64_t kMaxCells = 64;
    if (i1 < i0 || j1 < j0 || i1 - i0 >= kMaxCells || j1 - j0 >= kMaxCells ||
        (i1 - i0 + 1) * (j1 - j0 + 1) > kMaxCells) {
      return false;
    }
    std::vector<const std::vector<FactId>*>& buckets = engine_.grid_scratch();
    buckets.clear();
    std::size_t count = 0;
    auto visit = [&](std::uint64_t key) {
      auto it = grid.buckets.find(key);
      if (it == grid.buckets.end() || it->second.empty()) return;
      // Colliding keys share a bucket: walk each bucket once.
      if (std::find(buckets.begin(), buckets.end(), &it->second) != buckets.end()) return;
      buckets.push_back(&it->second);
      count += it->second.size();
    };
    for (std::int64_t i = i0; i <= i1 && count < cap; ++i) {
      for (std::int64_t j = j0; j <= j1 && count < cap; ++j) visit(GridCells::key(i, j));
    }
    visit(GridCells::kElsewhere);
    if (count >= cap) return false;
    // Walk a copy, as scan_band does: deeper levels may make facts of this predicate IN,
    // which grows these buckets. The cells hold a few times the rectangle's facts; the copy
    // leaves out the others, before the join reads their nodes (the bounds are widened, and
    // the tests still decide).
    std::vector<FactId>& facts = engine_.band_scratch(k);
    facts.clear();
    for (const std::vector<FactId>* b : buckets) {
      for (FactId f : *b) {
        const std::span<const Term> a = engine_.args(f);
        double xv = 0;
        double yv = 0;
        double size = 0;
        if (cells.x.of(a, xv, size) && cells.y.of(a, yv, size) &&
            (xv < bounds[0] || xv > bounds[1] || yv < bounds[2] || yv > bounds[3])) {
          continue;
        }
        facts.push_back(f);
      }
    }
    for (FactId f : facts) candidate(s, k, f);
    return true;
  }

  // The fact for a step whose arguments are all known, if it exists (IN or not).
  std::optional<FactId> probe(const Step& s) { return engine_.find(s.predicate, ground(s.args)); }

  // The arguments `ops` give under the current bindings (all known: no kBind, no kSkip), in a
  // scratch buffer valid until the next call.
  std::span<const Term> ground(const std::vector<ArgOp>& ops) {
    // Room for one atom (arity is at most 32), without initialising 32 terms per use.
    if (atom_.size() < kInlineArgs) atom_.resize(kInlineArgs);
    for (std::size_t i = 0; i < ops.size(); ++i) atom_[i] = value(ops[i]);
    return {atom_.data(), ops.size()};
  }

  // A band's bound, and the size of the numbers it was computed from (for the margin).
  bool bound(const BandBound& b, double& value, double& size) {
    if (b.linear && b.linear->evaluate(slots_, value, &size)) return value == value;
    Term t;
    if (!b.program.evaluate(slots_, stack_.data(), t, nullptr) || !t.is_number()) return false;
    value = t.to_double();
    // Relative to what the bound adds, not to its value: `?xa - abs(?ha)` is 0 for 1e12 and
    // 1e12, yet rounds by 1e-4.
    Term m;
    if (b.linear || !b.magnitude.evaluate(slots_, stack_.data(), m, nullptr) || !m.is_number()) {
      return false;
    }
    size = std::max(std::fabs(value), m.to_double());
    return value == value && size == size;  // NaN bounds nothing
  }

  void fail_test(const Step& s, const std::string& error) {
    if constexpr (kDerive) {
      ++rule->stats.test_failures;
      engine_.record_runtime_issue(*rule, s.literal, error);
    }
  }

  void leaf() {
    if constexpr (kDerive) {
      FactId head = engine_.find_or_create(rule->head, ground(rule->head_args));
      ++rule->stats.derivations;
      JustificationId j =
          engine_.new_justification(rule->id, head, in, out, {slots_, rule->derived_slots});
      engine_.on_new_justification(j);
    } else {
      (*emit)(*slot_vector);
    }
  }

  EngineImpl& engine_;
  const Plan& plan_;
  const std::vector<Term>& constants_;
  Term* slots_;
  std::vector<Term>& stack_;                         // scratch for test programs
  std::vector<Term>& atom_ = engine_.scratch_atom_;  // scratch for building atoms
};

}  // namespace

void EngineImpl::match_delta(RuleId id, int position, FactId delta) {
  CompiledRule& rule = rules_[id.value()];
  const Plan& plan = rule.delta_plans[static_cast<std::size_t>(position)];
  ++rule.stats.activations;
  ++rule.stats.candidates;
  // Matching never nests (new justifications only queue work), so one scratch area serves.
  scratch_slots_.resize(rule.slots.names.size());
  Matcher<true> m(*this, plan, rule.constants, scratch_slots_.data(), scratch_stack_);
  if (!m.match_args(args(delta), plan.delta_args)) return;
  m.rule = &rule;
  m.in.swap(scratch_in_);
  m.out.swap(scratch_out_);
  m.in.resize(rule.positive.size());
  m.out.resize(rule.negated_literal.size());
  m.delta_position = position;
  m.seq_limit = node(delta).seq;
  m.in[static_cast<std::size_t>(position)] = delta;
  m.run(0);
  m.in.swap(scratch_in_);
  m.out.swap(scratch_out_);
}

void EngineImpl::match_full(RuleId id) {
  CompiledRule& rule = rules_[id.value()];
  if (rule.aggregate >= 0) return;  // its results are computed, not matched
  ++rule.stats.activations;
  std::vector<Term> slots(rule.slots.names.size());
  std::vector<Term> stack;
  Matcher<true> m(*this, rule.full_plan, rule.constants, slots.data(), stack);
  m.rule = &rule;
  m.in.resize(rule.positive.size());
  m.out.resize(rule.negated_literal.size());
  m.seq_limit = seq_;  // facts made IN by this very match are joined later, as deltas
  m.run(0);
}

void EngineImpl::match_query(const Plan& plan, const std::vector<Term>& constants,
                             std::vector<Term>& slots,
                             const std::function<void(const std::vector<Term>&)>& emit) const {
  // Query mode never creates facts or justifications; the cast only lets both modes share one
  // matcher.
  std::vector<Term> stack;
  Matcher<false> m(const_cast<EngineImpl&>(*this), plan, constants, slots.data(),  // NOLINT
                   stack);
  m.emit = &emit;
  m.slot_vector = &slots;
  m.run(0);
}

}  // namespace scenekb::engine::internal
