#include "bands.h"

#include <algorithm>
#include <cstdio>
#include <map>

namespace scenekb::engine::internal {

namespace {

bool is_call(const Expr& e, const char* name, std::size_t argc) {
  return e.kind() == Expr::Kind::kCall && e.name() == name && e.args().size() == argc;
}

// Whether some variable of `e` passes `f`. Recursion here and below is bounded by
// Engine::kMaxExpressionDepth, which every rule's expressions are checked against.
bool mentions(const Expr& e, const VariableFilter& f) {
  if (e.kind() == Expr::Kind::kVariable) return f(e.name());
  if (e.kind() == Expr::Kind::kCall) {
    for (const Expr& a : e.args()) {
      if (mentions(a, f)) return true;
    }
  }
  return false;
}

bool only(const Expr& e, const VariableFilter& f) {
  if (e.kind() == Expr::Kind::kVariable) return f(e.name());
  if (e.kind() == Expr::Kind::kCall) {
    for (const Expr& a : e.args()) {
      if (!only(a, f)) return false;
    }
  }
  return true;
}

bool same(const Expr& a, const Expr& b) {
  if (a.kind() != b.kind()) return false;
  switch (a.kind()) {
    case Expr::Kind::kConstant:
      return a.constant_value() == b.constant_value();
    case Expr::Kind::kVariable:
      return a.name() == b.name();
    case Expr::Kind::kCall:
      break;
  }
  if (a.name() != b.name() || a.args().size() != b.args().size()) return false;
  for (std::size_t i = 0; i < a.args().size(); ++i) {
    if (!same(a.args()[i], b.args()[i])) return false;
  }
  return true;
}

std::optional<double> constant_of(const Expr& e) {
  const auto f = LinearForm::of(e, [](const std::string&) { return -1; });
  if (!f || !f->terms.empty() || !std::isfinite(f->constant)) return std::nullopt;
  return f->constant;
}

bool is_zero(const Expr& e) {
  const auto c = e.kind() == Expr::Kind::kConstant ? constant_of(e) : std::nullopt;
  return c && *c == 0;
}

// Arithmetic on bounds, dropping zeros so that a band reads as the test does and stays a
// linear form wherever the test is one.
Expr plus(Expr a, Expr b) {
  if (is_zero(a)) return b;
  if (is_zero(b)) return a;
  return std::move(a) + std::move(b);
}
Expr minus(Expr a, Expr b) {
  if (is_zero(b)) return a;
  if (is_zero(a)) return -std::move(b);
  return std::move(a) - std::move(b);
}
Expr scaled(Expr a, double k) {
  if (k == 1) return a;
  if (k == -1) return -std::move(a);
  return Expr(k) * std::move(a);
}

// `e` is at most `limit`, so `sqrt(e)` is at most this (and a square root or a square below
// `limit` has its base within +- this).
Expr root(const Expr& limit) {
  if (auto c = constant_of(limit)) return Expr(std::sqrt(std::max(*c, 0.0)));
  return Expr::call("sqrt", {Expr::call("max", {limit, Expr(0.0)})});
}
// The square of max(limit, 0): `sqrt(e) < limit` bounds e by it.
Expr square(const Expr& limit) {
  if (auto c = constant_of(limit)) return Expr(std::max(*c, 0.0) * std::max(*c, 0.0));
  const Expr m = Expr::call("max", {limit, Expr(0.0)});
  return m * m;
}

// The base of `e` if it is a square: `x * x` or `pow(x, 2)`.
const Expr* square_base(const Expr& e) {
  if (is_call(e, "*", 2) && same(e.args()[0], e.args()[1])) return &e.args()[0];
  if (is_call(e, "pow", 2)) {
    const auto exponent = constant_of(e.args()[1]);
    if (exponent && *exponent == 2) return &e.args()[0];
  }
  return nullptr;
}

bool non_negative_shape(const Expr& e) {
  return is_call(e, "abs", 1) || is_call(e, "sqrt", 1) ||
         (e.kind() == Expr::Kind::kCall && e.name() == "hypot") || square_base(e) != nullptr;
}

class Analysis {
 public:
  Analysis(const VariableFilter& fresh, const VariableFilter& known, std::vector<BandSpec>& out)
      : fresh_(fresh), known_(known), out_(out) {}

  void test(const Expr& t) {
    if (t.kind() != Expr::Kind::kCall || t.args().size() != 2) return;
    const std::string& op = t.name();
    const Expr& a = t.args()[0];
    const Expr& b = t.args()[1];
    if (op == "and") {
      test(a);
      test(b);
      return;
    }
    if (op == "==") {
      // Only a numeric equation (`?zb + ?hb == ?za`, `?x == 0.5`): `?t == ?u` and `?t == cube`
      // usually compare symbols, which have no place in an ordered index; a pattern that
      // shares the variable is the join for those.
      auto numeric = [](const Expr& e) {
        return e.kind() == Expr::Kind::kCall ||
               (e.kind() == Expr::Kind::kConstant && !e.constant_value().is_symbol());
      };
      if (!numeric(a) && !numeric(b)) return;
      at_most(a, b);
      at_most(b, a);
      return;
    }
    const bool less = op == "<" || op == "<=";
    const bool greater = op == ">" || op == ">=";
    if (!less && !greater) return;
    const Expr& small = less ? a : b;
    const Expr& large = less ? b : a;
    at_most(small, large);
  }

 private:
  // `small <= large`.
  void at_most(const Expr& small, const Expr& large) {
    if (only(large, known_)) {
      upper(small, large);
    } else if (only(small, known_)) {
      lower(large, small);
    } else {
      upper(minus(small, large), Expr(0));
    }
  }

  // e = sum(k * fresh) + rest, rest over known variables.
  struct Split {
    std::map<std::string, double> key;
    Expr rest{0};
  };

  std::optional<Split> split(const Expr& e) const {
    if (!mentions(e, fresh_)) {
      if (!only(e, known_)) return std::nullopt;
      return Split{{}, e};
    }
    if (e.kind() == Expr::Kind::kVariable) return Split{{{e.name(), 1.0}}, Expr(0)};
    if (e.kind() != Expr::Kind::kCall) return std::nullopt;
    if (is_call(e, "neg", 1)) {
      auto s = split(e.args()[0]);
      if (s) s = scale(std::move(*s), -1);
      return s;
    }
    if (e.args().size() != 2) return std::nullopt;
    const Expr& a = e.args()[0];
    const Expr& b = e.args()[1];
    if (e.name() == "+" || e.name() == "-") {
      auto sa = split(a);
      auto sb = split(b);
      if (!sa || !sb) return std::nullopt;
      const double sign = e.name() == "+" ? 1 : -1;
      for (const auto& [v, k] : sb->key) {
        double& merged = sa->key[v];
        // `?hb - ?hb`, `2 * ?xb - ?xb`: the test rounds relative to the terms it adds, and a
        // key that cancels them keeps no trace of their size (1e16 + 0.75 - 1e16 is 0 in
        // doubles), so no margin could cover it. Terms of one sign merge harmlessly.
        if (merged != 0 && (merged > 0) != (sign * k > 0)) return std::nullopt;
        merged += sign * k;
      }
      sa->rest = sign > 0 ? plus(std::move(sa->rest), std::move(sb->rest))
                          : minus(std::move(sa->rest), std::move(sb->rest));
      return sa;
    }
    if (e.name() == "*") {
      if (auto c = constant_of(a)) {
        auto s = split(b);
        if (s) s = scale(std::move(*s), *c);
        return s;
      }
      if (auto c = constant_of(b)) {
        auto s = split(a);
        if (s) s = scale(std::move(*s), *c);
        return s;
      }
      return std::nullopt;
    }
    if (e.name() == "/") {
      const auto c = constant_of(b);
      if (!c || *c == 0) return std::nullopt;
      auto s = split(a);
      if (s) s = scale(std::move(*s), 1 / *c);
      return s;
    }
    return std::nullopt;
  }

  static Split scale(Split s, double k) {
    for (auto& term : s.key) term.second *= k;
    s.rest = is_zero(s.rest) ? s.rest : scaled(std::move(s.rest), k);
    return s;
  }

  // key + rest <= limit (upper) or >= limit.
  void emit(const Split& s, const Expr& limit, bool is_upper) {
    LinearKey key;
    double lead = 0;
    for (const auto& [v, k] : s.key) {
      if (k == 0) continue;
      if (!std::isfinite(k)) return;
      if (lead == 0) lead = k;
      key.terms.emplace_back(v, k / lead);
    }
    if (key.terms.empty()) return;
    Expr bound = scaled(minus(limit, s.rest), 1 / lead);
    BandSpec spec{std::move(key), std::nullopt, std::nullopt};
    (is_upper == (lead > 0) ? spec.upper : spec.lower) = std::move(bound);
    out_.push_back(std::move(spec));
  }

  // What follows from e <= limit (limit over known variables).
  void upper(const Expr& e, const Expr& limit) {
    if (auto s = split(e)) {
      emit(*s, limit, true);
      return;
    }
    if (e.kind() != Expr::Kind::kCall) return;
    const auto& args = e.args();
    if (is_call(e, "abs", 1)) {
      upper(args[0], limit);
      lower(args[0], -limit);
    } else if (const Expr* base = square_base(e)) {
      const Expr r = root(limit);
      upper(*base, r);
      lower(*base, -r);
    } else if (e.name() == "hypot") {
      for (const Expr& a : args) {
        upper(a, limit);
        lower(a, -limit);
      }
    } else if (is_call(e, "sqrt", 1)) {
      upper(args[0], square(limit));
    } else if (is_call(e, "max", 2)) {
      upper(args[0], limit);
      upper(args[1], limit);
    } else if (is_call(e, "neg", 1)) {
      lower(args[0], -limit);
    } else if (is_call(e, "+", 2)) {
      for (int side = 0; side < 2; ++side) {
        const Expr& s = args[side];
        const Expr& o = args[1 - side];
        if (!mentions(s, fresh_)) continue;
        if (auto lo = lower_bound(o)) upper(s, minus(limit, *lo));
      }
    } else if (is_call(e, "-", 2)) {
      if (auto hi = upper_bound(args[1])) upper(args[0], plus(limit, *hi));
      if (auto lo = lower_bound(args[0])) lower(args[1], minus(*lo, limit));
    } else {
      by_constant(e, limit, true);
    }
  }

  // What follows from e >= limit.
  void lower(const Expr& e, const Expr& limit) {
    if (auto s = split(e)) {
      emit(*s, limit, false);
      return;
    }
    if (e.kind() != Expr::Kind::kCall) return;
    const auto& args = e.args();
    if (is_call(e, "min", 2)) {
      lower(args[0], limit);
      lower(args[1], limit);
    } else if (is_call(e, "sqrt", 1)) {
      lower(args[0], square(limit));
    } else if (is_call(e, "neg", 1)) {
      upper(args[0], -limit);
    } else if (is_call(e, "+", 2)) {
      for (int side = 0; side < 2; ++side) {
        const Expr& s = args[side];
        const Expr& o = args[1 - side];
        if (!mentions(s, fresh_)) continue;
        if (auto hi = upper_bound(o)) lower(s, minus(limit, *hi));
      }
    } else if (is_call(e, "-", 2)) {
      if (auto lo = lower_bound(args[1])) lower(args[0], plus(limit, *lo));
      if (auto hi = upper_bound(args[0])) upper(args[1], minus(*hi, limit));
    } else {
      by_constant(e, limit, false);
    }
  }

  // k * e or e / k with a constant k: the bound scales, and flips with a negative k.
  void by_constant(const Expr& e, const Expr& limit, bool is_upper) {
    if (e.args().size() != 2) return;
    const Expr* inner = nullptr;
    double k = 0;
    if (e.name() == "*") {
      if (auto c = constant_of(e.args()[0])) {
        inner = &e.args()[1];
        k = *c;
      } else if (auto d = constant_of(e.args()[1])) {
        inner = &e.args()[0];
        k = *d;
      }
    } else if (e.name() == "/") {
      if (auto c = constant_of(e.args()[1]); c && *c != 0) {
        inner = &e.args()[0];
        k = 1 / *c;
      }
    }
    if (inner == nullptr || k == 0 || !std::isfinite(k)) return;
    const Expr bound = scaled(limit, 1 / k);
    if (is_upper == (k > 0)) {
      upper(*inner, bound);
    } else {
      lower(*inner, bound);
    }
  }

  // The least value of `e`, as an expression over known variables, if one can be shown.
  std::optional<Expr> lower_bound(const Expr& e) const {
    if (only(e, known_)) return e;
    if (non_negative_shape(e)) return Expr(0);
    if (e.kind() != Expr::Kind::kCall) return std::nullopt;
    const auto& args = e.args();
    if (is_call(e, "neg", 1)) {
      auto hi = upper_bound(args[0]);
      if (hi) return -*hi;
      return std::nullopt;
    }
    if (args.size() != 2) return std::nullopt;
    if (e.name() == "+" || e.name() == "-") {
      auto a = lower_bound(args[0]);
      auto b = e.name() == "+" ? lower_bound(args[1]) : upper_bound(args[1]);
      if (!a || !b) return std::nullopt;
      return e.name() == "+" ? plus(*a, *b) : minus(*a, *b);
    }
    if (e.name() == "max") {
      auto a = lower_bound(args[0]);
      auto b = lower_bound(args[1]);
      if (a && b) return Expr::call("max", {*a, *b});
      return a ? a : b;
    }
    if (e.name() == "min") {
      auto a = lower_bound(args[0]);
      auto b = lower_bound(args[1]);
      if (a && b) return Expr::call("min", {*a, *b});
    }
    return std::nullopt;
  }

  // The greatest value of `e`, likewise.
  std::optional<Expr> upper_bound(const Expr& e) const {
    if (only(e, known_)) return e;
    if (e.kind() != Expr::Kind::kCall) return std::nullopt;
    const auto& args = e.args();
    if (is_call(e, "neg", 1)) {
      auto lo = lower_bound(args[0]);
      if (lo) return -*lo;
      return std::nullopt;
    }
    if (args.size() != 2) return std::nullopt;
    if (e.name() == "+" || e.name() == "-") {
      auto a = upper_bound(args[0]);
      auto b = e.name() == "+" ? upper_bound(args[1]) : lower_bound(args[1]);
      if (!a || !b) return std::nullopt;
      return e.name() == "+" ? plus(*a, *b) : minus(*a, *b);
    }
    if (e.name() == "min") {
      auto a = upper_bound(args[0]);
      auto b = upper_bound(args[1]);
      if (a && b) return Expr::call("min", {*a, *b});
      return a ? a : b;
    }
    if (e.name() == "max") {
      auto a = upper_bound(args[0]);
      auto b = upper_bound(args[1]);
      if (a && b) return Expr::call("max", {*a, *b});
    }
    return std::nullopt;
  }

  const VariableFilter& fresh_;
  const VariableFilter& known_;
  std::vector<BandSpec>& out_;
};

bool has_call(const Expr& e, const char* name) {
  if (e.kind() != Expr::Kind::kCall) return false;
  if (e.name() == name) return true;
  for (const Expr& a : e.args()) {
    if (has_call(a, name)) return true;
  }
  return false;
}

void first_unbound(const Expr& e, const VariableFilter& fresh, const VariableFilter& known,
                   std::string& out) {
  if (!out.empty()) return;
  if (e.kind() == Expr::Kind::kVariable && !fresh(e.name()) && !known(e.name())) out = e.name();
  if (e.kind() == Expr::Kind::kCall) {
    for (const Expr& a : e.args()) first_unbound(a, fresh, known, out);
  }
}

}  // namespace

std::string LinearKey::to_string() const {
  std::string out;
  for (const auto& [v, k] : terms) {
    Expr term = scaled(Expr::variable(v), std::fabs(k));
    if (out.empty()) {
      out = (k < 0 ? -term : term).to_string();
    } else {
      out += (k < 0 ? " - " : " + ") + term.to_string();
    }
  }
  return out;
}

namespace {

// A number as a person reads it: 0.06, not the 0.060000000000000005 that -0.01 + 0.07 is
// (15 digits keep 999999999998.5 whole).
std::string short_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.15g", v);
  std::string out = buffer;
  if (out.find_first_of(".en") == std::string::npos) out += ".0";
  return out;
}

}  // namespace

std::string plan_number(double v) { return short_number(v); }

Expr magnitude(const Expr& bound) {
  if (bound.kind() == Expr::Kind::kConstant) {
    const auto c = constant_of(bound);
    return Expr(c ? std::fabs(*c) : 0.0);
  }
  if (bound.kind() == Expr::Kind::kCall) {
    const auto& args = bound.args();
    if (is_call(bound, "neg", 1)) return magnitude(args[0]);
    if (is_call(bound, "+", 2) || is_call(bound, "-", 2)) {
      return magnitude(args[0]) + magnitude(args[1]);
    }
    if (is_call(bound, "*", 2)) {
      if (auto c = constant_of(args[0])) return Expr(std::fabs(*c)) * magnitude(args[1]);
      if (auto c = constant_of(args[1])) return Expr(std::fabs(*c)) * magnitude(args[0]);
    }
    if (is_call(bound, "/", 2)) {
      if (auto c = constant_of(args[1]); c && *c != 0) {
        return magnitude(args[0]) / Expr(std::fabs(*c));
      }
    }
  }
  return Expr::call("abs", {bound});
}

std::string bound_text(const Expr& bound) {
  std::vector<std::string> names;
  auto slot_of = [&](const std::string& v) {
    auto it = std::find(names.begin(), names.end(), v);
    if (it == names.end()) it = names.insert(names.end(), v);
    return static_cast<int>(it - names.begin());
  };
  const std::optional<LinearForm> f = LinearForm::of(bound, slot_of);
  const auto finite = [](const LinearForm& form) {
    return std::isfinite(form.constant) &&
           std::all_of(form.terms.begin(), form.terms.end(),
                       [](const auto& t) { return std::isfinite(t.second); });
  };
  if (!f || !finite(*f)) return bound.to_string();
  std::map<std::uint32_t, double> terms;  // each variable once, in order of appearance
  for (const auto& [slot, k] : f->terms) terms[slot] += k;
  std::string out;
  for (const auto& [slot, k] : terms) {
    if (k == 0) continue;
    const double m = std::fabs(k);
    const std::string variable = Expr::variable(names[slot]).to_string();
    const std::string term = m == 1 ? variable : short_number(m) + " * " + variable;
    out += out.empty() ? (k < 0 ? "-" + term : term) : (k < 0 ? " - " : " + ") + term;
  }
  if (out.empty()) return short_number(f->constant);
  if (f->constant != 0) {
    out += (f->constant < 0 ? " - " : " + ") + short_number(std::fabs(f->constant));
  }
  return out;
}

std::vector<BandSpec> extract_bands(const Expr& test, const VariableFilter& fresh,
                                    const VariableFilter& known) {
  std::vector<BandSpec> out;
  Analysis(fresh, known, out).test(test);
  return out;
}

std::string explain_no_band(const Expr& test, const VariableFilter& fresh,
                            const VariableFilter& known) {
  if (!mentions(test, fresh)) return "it reads nothing this scan binds";
  std::string later;
  first_unbound(test, fresh, known, later);
  if (!later.empty()) return "it reads " + Expr::variable(later).to_string() + ", bound later";
  if (has_call(test, "or")) return "a disjunction bounds no single range";
  if (test.kind() == Expr::Kind::kCall && test.name() == "!=") return "!= bounds no range";
  return "no bound on a linear form of what the scan binds follows from its shape";
}

std::optional<LinearForm> LinearForm::of(const Expr& e,
                                         const std::function<int(const std::string&)>& slot_of) {
  LinearForm out;
  switch (e.kind()) {
    case Expr::Kind::kConstant: {
      const Constant& c = e.constant_value();
      if (c.is_symbol()) return std::nullopt;
      out.constant = c.is_int() ? static_cast<double>(c.int_value()) : c.float_value();
      return out;
    }
    case Expr::Kind::kVariable: {
      const int slot = slot_of(e.name());
      if (slot < 0) return std::nullopt;
      out.terms.emplace_back(static_cast<std::uint32_t>(slot), 1.0);
      return out;
    }
    case Expr::Kind::kCall:
      break;
  }
  auto scale = [](LinearForm f, double k) {
    f.constant *= k;
    for (auto& term : f.terms) term.second *= k;
    return f;
  };
  const std::string& op = e.name();
  if (op == "neg" && e.args().size() == 1) {
    auto f = of(e.args()[0], slot_of);
    if (!f) return std::nullopt;
    return scale(*f, -1.0);
  }
  if (e.args().size() != 2) return std::nullopt;
  auto a = of(e.args()[0], slot_of);
  auto b = of(e.args()[1], slot_of);
  if (!a || !b) return std::nullopt;
  if (op == "+" || op == "-") {
    const double sign = op == "+" ? 1.0 : -1.0;
    a->constant += sign * b->constant;
    for (const auto& [slot, k] : b->terms) a->terms.emplace_back(slot, sign * k);
    return a;
  }
  if (op == "*" && a->terms.empty()) return scale(*b, a->constant);
  if (op == "*" && b->terms.empty()) return scale(*a, b->constant);
  if (op == "/" && b->terms.empty() && b->constant != 0) return scale(*a, 1 / b->constant);
  return std::nullopt;
}

}  // namespace scenekb::engine::internal
