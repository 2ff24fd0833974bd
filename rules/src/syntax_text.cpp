// Nodes as the language writes them (for messages and explain): to_text of syntax.h.
#include "scenekb/engine/syntax.h"
#include "scenekb/engine/value.h"
#include "syntax.h"

namespace scenekb::rules::internal {

namespace {

std::string operand_text(const Node& n, int parent, bool right) {
  std::string s = to_text(n);
  if (n.kind == Node::Kind::kCall && n.infix) {
    const int p = engine::infix_precedence(n.name);
    if (p < parent || (p == parent && (right || p == 4))) return "(" + s + ")";
  }
  return s;
}

std::string format_number(double v) {
  std::string s = std::to_string(v);
  // std::to_string gives 6 decimals; trim the zeros a person did not write.
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s += '0';
  }
  return s;
}

}  // namespace

std::string to_text(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kInt:
      return std::to_string(n.int_value);
    case Node::Kind::kFloat:
      return format_number(n.float_value);
    case Node::Kind::kSymbol:
      return n.name;
    case Node::Kind::kString:
      return "'" + n.name + "'";
    case Node::Kind::kVariable:
      return "?" + n.name;
    case Node::Kind::kParam:
      return "$" + n.name;
    case Node::Kind::kWildcard:
      return "_";
    case Node::Kind::kField:
      return (n.args.empty() ? std::string() : operand_text(n.args[0], 9, false)) + "." + n.name;
    case Node::Kind::kCall:
      break;
  }
  if (n.infix && n.args.size() == 2) {
    const int p = engine::infix_precedence(n.name);
    return operand_text(n.args[0], p, false) + " " + n.name + " " +
           operand_text(n.args[1], p, true);
  }
  if (n.name == "not" && n.args.size() == 1) return "not " + operand_text(n.args[0], 3, false);
  if (n.name == "neg" && n.args.size() == 1) return "-" + operand_text(n.args[0], 7, false);
  std::string s = n.name + "(";
  for (std::size_t i = 0; i < n.args.size(); ++i) {
    s += (i ? ", " : "") + (n.args[i].label.empty() ? "" : n.args[i].label + "=") +
         to_text(n.args[i]);
  }
  return s + ")";
}

}  // namespace scenekb::rules::internal
