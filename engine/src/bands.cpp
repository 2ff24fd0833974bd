#include "bands.h"

namespace scenekb::engine::internal {

namespace {

using Known = std::function<bool(const std::string&)>;

bool mentions(const Expr& e, const std::string& v) {
  if (e.kind() == Expr::Kind::kVariable) return e.name() == v;
  if (e.kind() == Expr::Kind::kCall) {
    for (const Expr& a : e.args()) {
      if (mentions(a, v)) return true;
    }
  }
  return false;
}

bool only_known(const Expr& e, const Known& known) {
  if (e.kind() == Expr::Kind::kVariable) return known(e.name());
  if (e.kind() == Expr::Kind::kCall) {
    for (const Expr& a : e.args()) {
      if (!only_known(a, known)) return false;
    }
  }
  return true;
}

bool is_call(const Expr& e, const char* name, std::size_t argc) {
  return e.kind() == Expr::Kind::kCall && e.name() == name && e.args().size() == argc;
}

/// Writes `e` as `sign * v + rest` with `rest` free of v, if `e` is a sum or difference in
/// which v appears once with coefficient +-1.
bool isolate(const Expr& e, const std::string& v, int& sign, Expr& rest) {
  if (e.kind() == Expr::Kind::kVariable && e.name() == v) {
    sign = 1;
    rest = Expr(0);
    return true;
  }
  if (is_call(e, "neg", 1)) {
    if (!isolate(e.args()[0], v, sign, rest)) return false;
    sign = -sign;
    rest = -rest;
    return true;
  }
  if (is_call(e, "+", 2) || is_call(e, "-", 2)) {
    const bool minus = e.name() == "-";
    const Expr& a = e.args()[0];
    const Expr& b = e.args()[1];
    const bool in_a = mentions(a, v);
    const bool in_b = mentions(b, v);
    if (in_a == in_b) return false;
    if (in_a) {
      if (!isolate(a, v, sign, rest)) return false;
      rest = minus ? rest - b : rest + b;
      return true;
    }
    if (!isolate(b, v, sign, rest)) return false;
    if (minus) {
      sign = -sign;
      rest = a - rest;
    } else {
      rest = a + rest;
    }
    return true;
  }
  return false;
}

/// |linear| < limit  =>  v within (-sign*rest) +- limit.
void abs_band(const Expr& linear, const Expr& limit, const std::string& v, const Known& known,
              std::vector<BandSpec>& out) {
  int sign = 0;
  Expr rest(0);
  if (!only_known(limit, known) || !isolate(linear, v, sign, rest) || !only_known(rest, known)) {
    return;
  }
  Expr centre = sign > 0 ? -rest : rest;
  out.push_back({centre - limit, centre + limit});
}

void bands_of(const Expr& test, const std::string& v, const Known& known,
              std::vector<BandSpec>& out) {
  if (test.kind() != Expr::Kind::kCall || test.args().size() != 2) return;
  const std::string& op = test.name();
  const Expr& a = test.args()[0];
  const Expr& b = test.args()[1];
  if (op == "and") {
    bands_of(a, v, known, out);
    bands_of(b, v, known, out);
    return;
  }
  const bool less = op == "<" || op == "<=";
  const bool greater = op == ">" || op == ">=";
  if (!less && !greater) return;
  // Normalise to `small < large`.
  const Expr& small = less ? a : b;
  const Expr& large = less ? b : a;
  if (is_call(small, "abs", 1) && !mentions(large, v)) {
    abs_band(small.args()[0], large, v, known, out);
    return;
  }
  if (small.kind() == Expr::Kind::kCall && small.name() == "hypot" && !mentions(large, v)) {
    for (const Expr& term : small.args()) {
      if (mentions(term, v)) abs_band(term, large, v, known, out);
    }
    return;
  }
  // small - large < 0, linear in v.
  int sign = 0;
  Expr rest(0);
  if (!isolate(small - large, v, sign, rest) || !only_known(rest, known)) return;
  // sign*v + rest < 0  =>  v < -rest (sign > 0) or v > rest (sign < 0).
  if (sign > 0) {
    out.push_back({std::nullopt, -rest});
  } else {
    out.push_back({rest, std::nullopt});
  }
}

}  // namespace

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
  auto scaled = [](LinearForm f, double k) {
    f.constant *= k;
    for (auto& term : f.terms) term.second *= k;
    return f;
  };
  const std::string& op = e.name();
  if (op == "neg" && e.args().size() == 1) {
    auto f = of(e.args()[0], slot_of);
    if (!f) return std::nullopt;
    return scaled(*f, -1.0);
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
  if (op == "*" && a->terms.empty()) return scaled(*b, a->constant);
  if (op == "*" && b->terms.empty()) return scaled(*a, b->constant);
  return std::nullopt;
}

std::vector<BandSpec> extract_bands(const Expr& test, const std::string& variable,
                                    const Known& known) {
  std::vector<BandSpec> out;
  bands_of(test, variable, known, out);
  return out;
}

}  // namespace scenekb::engine::internal
