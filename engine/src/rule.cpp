#include "scenekb/engine/rule.h"

#include <utility>

namespace scenekb::engine {

PatternArg PatternArg::variable(std::string name) { return {Kind::kVariable, std::move(name)}; }
PatternArg PatternArg::wildcard() { return {Kind::kWildcard, "_"}; }

Literal Literal::positive(Pattern p) {
  Literal l;
  l.kind = Kind::kPositive;
  l.location = p.location;
  l.pattern = std::move(p);
  return l;
}

Literal Literal::negated(Pattern p) {
  Literal l = positive(std::move(p));
  l.kind = Kind::kNegated;
  return l;
}

Literal Literal::test(Expr e) {
  Literal l;
  l.kind = Kind::kTest;
  l.location = e.location;
  l.expr = std::move(e);
  return l;
}

Literal Literal::assign(std::string variable, Expr e) {
  Literal l = test(std::move(e));
  l.kind = Kind::kAssign;
  l.variable = std::move(variable);
  return l;
}

Literal Literal::aggregated(std::string variable, Aggregate a) {
  Literal l;
  l.kind = Kind::kAggregate;
  l.variable = std::move(variable);
  l.aggregate = std::make_shared<const Aggregate>(std::move(a));
  return l;
}

const char* aggregate_name(Aggregate::Op op) {
  switch (op) {
    case Aggregate::Op::kCount:
      return "count";
    case Aggregate::Op::kSum:
      return "sum";
    case Aggregate::Op::kMin:
      return "min";
    case Aggregate::Op::kMax:
      return "max";
    case Aggregate::Op::kArgMin:
      return "argmin";
    case Aggregate::Op::kArgMax:
      break;
  }
  return "argmax";
}

RuleBuilder::RuleBuilder(std::string name) { rule_.name = std::move(name); }

RuleBuilder& RuleBuilder::when(std::string predicate, std::vector<PatternArg> args) {
  rule_.body.push_back(Literal::positive({std::move(predicate), std::move(args), {}}));
  return *this;
}

RuleBuilder& RuleBuilder::unless(std::string predicate, std::vector<PatternArg> args) {
  rule_.body.push_back(Literal::negated({std::move(predicate), std::move(args), {}}));
  return *this;
}

RuleBuilder& RuleBuilder::aggregate(std::string variable, Aggregate a) {
  rule_.body.push_back(Literal::aggregated(std::move(variable), std::move(a)));
  return *this;
}

RuleBuilder& RuleBuilder::test(Expr e) {
  rule_.body.push_back(Literal::test(std::move(e)));
  return *this;
}

RuleBuilder& RuleBuilder::let(std::string variable, Expr e) {
  rule_.body.push_back(Literal::assign(std::move(variable), std::move(e)));
  return *this;
}

RuleBuilder& RuleBuilder::at(SourceLocation location) {
  rule_.location = std::move(location);
  return *this;
}

Rule RuleBuilder::then(std::string predicate, std::vector<PatternArg> args) {
  rule_.head = {std::move(predicate), std::move(args), rule_.location};
  return rule_;
}

UpdateRuleBuilder::UpdateRuleBuilder(std::string name) { rule_.name = std::move(name); }

UpdateRuleBuilder& UpdateRuleBuilder::on(std::string event, std::vector<PatternArg> args) {
  rule_.trigger = {std::move(event), std::move(args), {}};
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::on_in(std::string predicate, std::vector<PatternArg> args) {
  on(std::move(predicate), std::move(args));
  rule_.on = UpdateRule::On::kIn;
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::on_out(std::string predicate, std::vector<PatternArg> args) {
  on(std::move(predicate), std::move(args));
  rule_.on = UpdateRule::On::kOut;
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::when(std::string predicate, std::vector<PatternArg> args) {
  rule_.conditions.push_back(Literal::positive({std::move(predicate), std::move(args), {}}));
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::unless(std::string predicate, std::vector<PatternArg> args) {
  rule_.conditions.push_back(Literal::negated({std::move(predicate), std::move(args), {}}));
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::test(Expr e) {
  rule_.conditions.push_back(Literal::test(std::move(e)));
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::let(std::string variable, Expr e) {
  rule_.conditions.push_back(Literal::assign(std::move(variable), std::move(e)));
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::assert_fact(std::string predicate, std::vector<Expr> args) {
  Action a;
  a.kind = Action::Kind::kAssert;
  a.predicate = std::move(predicate);
  for (Expr& e : args) a.args.emplace_back(std::move(e));
  rule_.actions.push_back(std::move(a));
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::fresh(std::string variable, std::string prefix) {
  rule_.fresh.push_back({std::move(variable), std::move(prefix)});
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::retract_fact(std::string predicate,
                                                   std::vector<std::optional<Expr>> args) {
  Action a;
  a.kind = Action::Kind::kRetract;
  a.predicate = std::move(predicate);
  a.args = std::move(args);
  rule_.actions.push_back(std::move(a));
  return *this;
}

UpdateRuleBuilder& UpdateRuleBuilder::at(SourceLocation location) {
  rule_.location = std::move(location);
  return *this;
}

}  // namespace scenekb::engine
