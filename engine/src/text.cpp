#include "text.h"

#include "aggregates.h"

namespace scenekb::engine::internal {

namespace {

std::string var_name(const std::string& name) { return (name.starts_with("?") ? "" : "?") + name; }

}  // namespace

std::string render_pattern(const Pattern& pattern, const SlotMap& slots,
                           const std::vector<Term>& values, const std::vector<char>& bound,
                           const SymbolTable& symbols) {
  std::string s = pattern.predicate;
  if (pattern.args.empty()) return s;
  s += '(';
  for (std::size_t i = 0; i < pattern.args.size(); ++i) {
    const PatternArg& a = pattern.args[i];
    s += i ? ", " : "";
    if (a.kind() == PatternArg::Kind::kVariable) {
      int slot = slots.find(a.variable_name());
      if (slot >= 0 && static_cast<std::size_t>(slot) < bound.size() &&
          bound[static_cast<std::size_t>(slot)]) {
        s += format_term(values[static_cast<std::size_t>(slot)], symbols);
      } else {
        s += var_name(a.variable_name());
      }
    } else if (a.kind() == PatternArg::Kind::kConstant) {
      s += a.constant_value().to_text();
    } else {
      s += "_";
    }
  }
  return s + ')';
}

namespace {

// The pattern as written: nothing is bound.
std::string pattern_text(const Pattern& pattern) {
  return render_pattern(pattern, SlotMap{}, {}, {}, SymbolTable{});
}

}  // namespace

std::string literal_text(const Literal& literal) {
  switch (literal.kind) {
    case Literal::Kind::kPositive:
      return pattern_text(literal.pattern);
    case Literal::Kind::kNegated:
      return "not " + pattern_text(literal.pattern);
    case Literal::Kind::kTest:
      return literal.text.empty() ? literal.expr.to_string() : literal.text;
    case Literal::Kind::kAssign:
      return var_name(literal.variable) + " = " + literal.expr.to_string();
    case Literal::Kind::kAggregate:
      return var_name(literal.variable) + " = " + aggregate_text(*literal.aggregate);
  }
  return {};
}

std::string aggregate_text(const Aggregate& a) {
  std::string s = std::string(aggregate_name(a.op)) + "(";
  if (a.op == Aggregate::Op::kArgMin || a.op == Aggregate::Op::kArgMax) {
    s += var_name(a.witness) + ", ";
  }
  if (a.value) s += a.value->to_string() + " | ";
  for (std::size_t i = 0; i < a.body.size(); ++i) {
    s += (i ? ", " : "") + literal_text(a.body[i]);
  }
  return s + ")";
}

std::string evaluated_text(const Expr& test, const std::vector<std::string>& operands) {
  if (test.kind() != Expr::Kind::kCall) return test.to_string();
  static const char* const kInfix[] = {
      "+", "-", "*", "/", "<", "<=", ">", ">=", "==", "!=", "and", "or"};
  if (operands.size() == 2) {
    for (const char* op : kInfix) {
      if (test.name() == op) return operands[0] + " " + op + " " + operands[1];
    }
  }
  if (test.name() == "not" && operands.size() == 1) return "not " + operands[0];
  std::string s = test.name() + "(";
  for (std::size_t i = 0; i < operands.size(); ++i) s += (i ? ", " : "") + operands[i];
  return s + ")";
}

std::string binding_name(const std::string& variable) {
  if (variable == kAggregateValue) return "value";
  return variable.starts_with(kAggregateWildcard) ? "_" : var_name(variable);
}

std::string bindings_joined(const std::vector<Binding>& bindings) {
  std::string s;
  for (std::size_t i = 0; i < bindings.size(); ++i) {
    s.append(i ? ", " : "").append(bindings[i].first).append("=").append(bindings[i].second);
  }
  return s;
}

std::vector<Binding> bindings_text(const SlotMap& slots, const std::vector<Term>& values,
                                   const std::vector<char>& bound, const SymbolTable& symbols) {
  std::vector<Binding> out;
  std::string record;  // the record whose slots are being joined: `?p` of `?p.x`, `?p.y`
  for (std::size_t i = 0; i < slots.names.size() && i < values.size(); ++i) {
    if (i >= bound.size() || !bound[i]) continue;
    const std::string& name = slots.names[i];
    // The value of an attribute read in an expression (`pose(?o).at.x`) is the premise the
    // read matched, shown below: not a variable of the author's.
    if (name.find('(') != std::string::npos) continue;
    const std::string value = format_term(values[i], symbols);
    // A record's slots (`p.x`, `p.y`, `p.z`, made by the rule compiler) are one value.
    const std::size_t dot = name.find('.');
    if (dot != std::string::npos && dot > 0) {
      const std::string base = binding_name(name.substr(0, dot));
      if (base == record && !out.empty()) {
        out.back().second.insert(out.back().second.size() - 1, ", " + value);
      } else {
        out.emplace_back(base, "(" + value + ")");
        record = base;
      }
      continue;
    }
    record.clear();
    out.emplace_back(binding_name(name), value);
  }
  return out;
}

}  // namespace scenekb::engine::internal
