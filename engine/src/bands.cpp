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

std::vector<BandSpec> extract_bands(const Expr& test, const std::string& variable,
                                    const Known& known) {
  std::vector<BandSpec> out;
  bands_of(test, variable, known, out);
  return out;
}

}  // namespace scenekb::engine::internal
