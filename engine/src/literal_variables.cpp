#include "literal_variables.h"

#include <algorithm>

#include "program.h"

namespace scenekb::engine::internal {

void pattern_variables(const Pattern& p, std::vector<std::string>& out) {
  for (const PatternArg& a : p.args) {
    if (a.kind() == PatternArg::Kind::kVariable &&
        std::find(out.begin(), out.end(), a.variable_name()) == out.end()) {
      out.push_back(a.variable_name());
    }
  }
}

std::vector<std::string> literal_variables(const Literal& l) {
  std::vector<std::string> vars;
  switch (l.kind) {
    case Literal::Kind::kPositive:
    case Literal::Kind::kNegated:
      pattern_variables(l.pattern, vars);
      break;
    case Literal::Kind::kTest:
      collect_variables(l.expr, vars);
      break;
    case Literal::Kind::kAssign:
      collect_variables(l.expr, vars);
      if (std::find(vars.begin(), vars.end(), l.variable) == vars.end()) vars.push_back(l.variable);
      break;
    case Literal::Kind::kAggregate:
      // Rules lose their aggregates before planning (split_aggregates); this serves
      // callers that only collect names.
      if (l.aggregate) {
        for (const Literal& inner : l.aggregate->body) {
          for (std::string& v : literal_variables(inner)) {
            if (std::find(vars.begin(), vars.end(), v) == vars.end()) vars.push_back(std::move(v));
          }
        }
      }
      if (std::find(vars.begin(), vars.end(), l.variable) == vars.end()) vars.push_back(l.variable);
      break;
  }
  return vars;
}

std::set<std::string> binding_variables(const std::vector<Literal>& body) {
  std::set<std::string> out;
  for (const Literal& l : body) {
    if (l.kind == Literal::Kind::kPositive) {
      for (const PatternArg& a : l.pattern.args) {
        if (a.kind() == PatternArg::Kind::kVariable) out.insert(a.variable_name());
      }
    } else if (l.kind == Literal::Kind::kAssign) {
      out.insert(l.variable);
    }
  }
  return out;
}

void number_literals(const std::vector<Literal>& body, std::vector<int>& positive,
                     std::vector<int>& negated) {
  positive.assign(body.size(), -1);
  negated.assign(body.size(), -1);
  int p = 0;
  int n = 0;
  for (std::size_t i = 0; i < body.size(); ++i) {
    if (body[i].kind == Literal::Kind::kPositive) positive[i] = p++;
    if (body[i].kind == Literal::Kind::kNegated) negated[i] = n++;
  }
}

SourceLocation where(const Literal& l, const SourceLocation& fallback) {
  if (l.location.known()) return l.location;
  if (l.pattern.location.known()) return l.pattern.location;
  return fallback;
}

std::string var_text(const std::string& name) { return (name.starts_with("?") ? "" : "?") + name; }

}  // namespace scenekb::engine::internal
