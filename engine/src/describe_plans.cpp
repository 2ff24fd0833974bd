// Engine::describe_plans: the plans the engine holds, as text a rule author reads. The steps
// are the plans' own; the reasons a scan has no band are worked out again from the same
// analysis the planner ran (bands.h), with the variables known at that step.
#include <algorithm>

#include "bands.h"
#include "engine_impl.h"
#include "literal_variables.h"
#include "program.h"
#include "scenekb/engine/engine.h"
#include "text.h"

namespace scenekb::engine {

namespace {

using internal::ArgOp;
using internal::Band;
using internal::Plan;
using internal::SlotMap;
using internal::Step;

class Describer {
 public:
  Describer(const internal::EngineImpl& e, const std::vector<Literal>& body, const SlotMap& slots,
            const std::vector<Term>& constants, std::string file)
      : e_(e), body_(body), slots_(slots), constants_(constants), file_(std::move(file)) {}

  std::vector<PlanStep> steps(const Plan& plan, const std::vector<ArgOp>& bound_first) {
    bound_.assign(slots_.names.size(), 0);
    mark(bound_first);
    mark(plan.delta_args);
    std::vector<PlanStep> out;
    for (std::size_t k = 0; k < plan.steps.size(); ++k) {
      const Step& s = plan.steps[k];
      const Literal& l = body_[s.literal];
      PlanStep step;
      step.condition = internal::literal_text(l);
      step.location = l.location;
      switch (s.kind) {
        case Step::Kind::kScan:
          step.kind = PlanStep::Kind::kScan;
          scan(plan, k, step);
          mark(s.args);
          break;
        case Step::Kind::kNegation:
          step.kind = PlanStep::Kind::kNegation;
          step.access = access(s);
          break;
        case Step::Kind::kTest:
          step.kind = PlanStep::Kind::kTest;
          break;
        case Step::Kind::kAssign:
          step.kind = PlanStep::Kind::kAssign;
          if (s.slot < bound_.size()) bound_[s.slot] = 1;
          break;
      }
      out.push_back(std::move(step));
    }
    return out;
  }

 private:
  void mark(const std::vector<ArgOp>& ops) {
    for (const ArgOp& op : ops) {
      if (op.kind == ArgOp::Kind::kBind && op.value < bound_.size()) bound_[op.value] = 1;
    }
  }

  std::string op_text(const ArgOp& op) const {
    if (op.kind == ArgOp::Kind::kCheckConst) return format_term(constants_[op.value], e_.symbols_);
    return internal::var_text(slots_.names[op.value]);
  }

  std::string access(const Step& s) const {
    if (s.index == Step::kProbeAtom) return "the one atom (every argument known)";
    if (s.index >= 0) {
      std::string keys;
      for (const ArgOp& op : s.key) keys += (keys.empty() ? "" : ", ") + op_text(op);
      return "hash index on " + keys;
    }
    return "every fact";
  }

  void scan(const Plan& plan, std::size_t k, PlanStep& out) const {
    const Step& s = plan.steps[k];
    out.access = access(s);
    if (s.index != Step::kScanAll) return;  // a hash key or one atom: nothing to bound
    const internal::PredicateData& p = e_.pred(s.predicate);
    if (!s.bands.empty()) {
      out.access = "ordered index";
      if (s.grid >= 0) {
        const auto& cells = *p.indexes[static_cast<std::size_t>(s.grid)].grid;
        out.access = "grid of " + number(cells.x_size) + " x " + number(cells.y_size) +
                     " cells (or an ordered index when narrower)";
      }
      out.access += ", once " + body_[s.literal].pattern.predicate + " has " +
                    std::to_string(e_.options_.range_scan_min_facts) + " facts";
      for (const Band& b : s.bands) out.notes.push_back("band " + band_text(s, b));
    }
    // Say why each later test that reads what the scan binds gives no band.
    const internal::VariableFilter fresh = this->fresh(s);
    const internal::VariableFilter known = this->known();
    for (std::size_t j = k + 1; j < plan.steps.size(); ++j) {
      const Step& later = plan.steps[j];
      if (later.kind != Step::Kind::kTest) continue;
      const Literal& test = body_[later.literal];
      if (test.kind != Literal::Kind::kTest) continue;
      std::vector<std::string> vars;
      internal::collect_variables(test.expr, vars);
      if (std::none_of(vars.begin(), vars.end(), fresh)) continue;
      if (test.expr.kind() == Expr::Kind::kCall && test.expr.name() == "!=") continue;
      const bool used = std::any_of(s.bands.begin(), s.bands.end(), [&](const Band& b) {
        return std::find(b.tests.begin(), b.tests.end(), later.literal) != b.tests.end();
      });
      if (used) continue;
      std::string why = internal::extract_bands(test.expr, fresh, known).empty()
                            ? internal::explain_no_band(test.expr, fresh, known)
                            : "its bounds are constants, and a plan that runs once makes no "
                              "ordered index for them";
      out.notes.push_back("no band from " + internal::literal_text(test) +
                          (test.location.known() ? " (" + where(test.location) + ")" : "") + ": " +
                          why);
    }
  }

  // The band's bounds, worked out again from its tests as the planner did (bands.h), with the
  // variables known before the scan; plans keep no text of their own.
  std::string band_text(const Step& s, const Band& b) const {
    const internal::RangeKey& key =
        e_.pred(s.predicate).ranges[static_cast<std::size_t>(b.range)].key;
    std::string key_text;
    std::vector<std::string> lower;
    std::vector<std::string> upper;
    std::string from;
    for (std::uint32_t literal : b.tests) {
      const Literal& test = body_[literal];
      for (const internal::BandSpec& spec : internal::extract_bands(test.expr, fresh(s), known())) {
        internal::RangeKey k;
        for (const auto& [v, coefficient] : spec.key.terms) {
          k.terms.emplace_back(static_cast<std::uint32_t>(argument_of(s, v)), coefficient);
        }
        std::sort(k.terms.begin(), k.terms.end());
        if (k != key) continue;
        key_text = spec.key.to_string();
        if (spec.lower) lower.push_back(internal::bound_text(*spec.lower));
        if (spec.upper) upper.push_back(internal::bound_text(*spec.upper));
      }
      from += (from.empty() ? "" : ", ") +
              (test.location.known() ? where(test.location) : internal::literal_text(test));
    }
    auto side = [](const std::vector<std::string>& bounds, const char* combine) {
      if (bounds.size() == 1) return bounds.front();
      std::string out = std::string(combine) + "(";
      for (std::size_t i = 0; i < bounds.size(); ++i) out += (i ? ", " : "") + bounds[i];
      return out + ")";
    };
    std::string out;
    if (!lower.empty()) out += side(lower, "max") + " <= ";
    out += key_text;
    if (!upper.empty()) out += " <= " + side(upper, "min");
    return out + " (from " + from + ")";
  }

  // The argument each variable the scan binds is first bound at, -1 for others.
  int argument_of(const Step& s, const std::string& v) const {
    for (std::uint32_t arg = 0; arg < s.args.size(); ++arg) {
      const ArgOp& op = s.args[arg];
      if (op.kind == ArgOp::Kind::kBind && slots_.names[op.value] == v)
        return static_cast<int>(arg);
    }
    return -1;
  }
  internal::VariableFilter fresh(const Step& s) const {
    return [this, &s](const std::string& v) { return argument_of(s, v) >= 0; };
  }
  internal::VariableFilter known() const {
    return [this](const std::string& v) {
      const int slot = slots_.find(v);
      return slot >= 0 && static_cast<std::size_t>(slot) < bound_.size() &&
             bound_[static_cast<std::size_t>(slot)] != 0;
    };
  }

  static std::string number(double v) { return internal::plan_number(v); }

  // `line:col` within the plan's own file, the whole location elsewhere.
  std::string where(const SourceLocation& loc) const {
    if (loc.file != file_ || loc.line == 0) return loc.to_string();
    return std::to_string(loc.line) + (loc.column > 0 ? ":" + std::to_string(loc.column) : "");
  }

  const internal::EngineImpl& e_;
  const std::vector<Literal>& body_;
  const SlotMap& slots_;
  const std::vector<Term>& constants_;
  std::string file_;
  std::vector<char> bound_;
};

std::string start_of(const internal::CompiledRule& r, const Plan& plan) {
  for (std::size_t l = 0; l < r.derive_body.size() && l < r.positive_number.size(); ++l) {
    if (r.positive_number[l] == plan.delta_position) {
      return "from a new " + internal::literal_text(r.derive_body[l]);
    }
  }
  return "from a new fact";
}

}  // namespace

std::string PlanDescription::to_string() const {
  std::string out = owner;
  if (location.known()) out += " (" + location.to_string() + ")";
  out += ", " + start + ":\n";
  const char* kinds[] = {"scan", "test", "let", "check"};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PlanStep& s = steps[i];
    out +=
        "  " + std::to_string(i + 1) + ". " + kinds[static_cast<int>(s.kind)] + " " + s.condition;
    if (!s.access.empty()) out += ": " + s.access;
    out += "\n";
    for (const std::string& n : s.notes) out += "       " + n + "\n";
  }
  if (steps.empty()) out += "  (nothing else to match)\n";
  return out;
}

std::vector<PlanDescription> Engine::describe_plans() const {
  const internal::EngineImpl& e = impl();
  std::vector<PlanDescription> out;
  for (const internal::CompiledRule& r : e.rules()) {
    if (!r.alive || r.aggregate >= 0) continue;
    std::string owner = "rule " + r.source.name;
    if (r.auxiliary && r.parent.valid()) {
      owner =
          "rule " + e.rules()[r.parent.value()].source.name + " (its part " + r.source.name + ")";
    }
    for (const Plan& plan : r.delta_plans) {
      Describer d(e, r.derive_body, r.slots, r.constants, r.location.file);
      out.push_back({owner, r.location, start_of(r, plan), d.steps(plan, {})});
    }
  }
  for (const internal::CompiledUpdate& u : e.updates()) {
    if (!u.alive) continue;
    for (std::size_t b = 0; b < u.branches.size(); ++b) {
      const std::vector<Literal>& body =
          b == 0 ? u.source.conditions : u.source.otherwise[b - 1].conditions;
      Describer d(e, body, u.slots, u.constants, u.source.location.file);
      std::string start = b == 0 ? "from its trigger" : "alternative " + std::to_string(b);
      start += " " + internal::literal_text(Literal::positive(u.source.trigger));
      out.push_back({"update " + u.source.name, u.source.location, start,
                     d.steps(u.branches[b].plan, u.trigger_args)});
    }
  }
  return out;
}

}  // namespace scenekb::engine
