// The geometry as rule built-ins: registered, pure, and refusing what is not a box.
#include <gtest/gtest.h>

#include "scenekb/engine/engine.h"
#include "scenekb/kb/builtins.h"

namespace scenekb::kb {
namespace {

using engine::BuiltinError;
using engine::Term;

Term call(const engine::Builtins& b, const char* name, const std::vector<double>& args) {
  std::vector<Term> terms;
  terms.reserve(args.size());
  for (double a : args) terms.push_back(Term::real(a));
  const engine::Builtins::Entry* e = b.find(name);
  EXPECT_NE(e, nullptr) << name;
  EXPECT_EQ(e->arity, static_cast<int>(args.size())) << name;
  return e->function(terms);
}

TEST(GeometryBuiltins, EveryFunctionIsRegisteredWithItsArity) {
  engine::Builtins b;
  add_geometry(b);
  // Two stacked 5 cm cubes, unrotated.
  EXPECT_DOUBLE_EQ(call(b, "box_bottom", {0.075, 1, 0, 0, 0, 0.05, 0.05, 0.05}).as_float(), 0.05);
  EXPECT_DOUBLE_EQ(call(b, "box_top", {0.025, 1, 0, 0, 0, 0.05, 0.05, 0.05}).as_float(), 0.05);
  const std::vector<double> a = {0, 0, 1, 0, 0, 0, 0.05, 0.05, 0.05};
  std::vector<double> two = a;
  for (double v : std::vector<double>{0.07, 0, 1, 0, 0, 0, 0.05, 0.05, 0.05}) two.push_back(v);
  EXPECT_NEAR(call(b, "footprint_gap", two).as_float(), 0.02, 1e-12);
  EXPECT_EQ(call(b, "footprint_overlap", two).as_float(), 0.0);
  EXPECT_EQ(call(b, "in_box", {0, 0, 0.01, 0, 0, 0.025, 1, 0, 0, 0, 0.05, 0.05, 0.05}).as_int(), 1);
  // A camera at 0.5 m above the origin, looking straight down (+z of the camera = -z).
  EXPECT_EQ(call(b, "in_view", {0, 0, 0, 0, 0, 0.5, 0, 1, 0, 0, 58, 45, 0, 0.3, 4}).as_int(), 1);
  EXPECT_EQ(call(b, "in_view", {1, 0, 0, 0, 0, 0.5, 0, 1, 0, 0, 58, 45, 0, 0.3, 4}).as_int(), 0);
}

TEST(GeometryBuiltins, WhatIsNotABoxIsABuiltinError) {
  engine::Builtins b;
  add_geometry(b);
  const engine::Builtins::Entry* bottom = b.find("box_bottom");
  std::vector<Term> zero_quaternion = {Term::real(0),    Term::real(0),   Term::real(0),
                                       Term::real(0),    Term::real(0),   Term::real(0.05),
                                       Term::real(0.05), Term::real(0.05)};
  EXPECT_THROW(bottom->function(zero_quaternion), BuiltinError);
  std::vector<Term> negative = {Term::real(0),    Term::real(1),   Term::real(0),
                                Term::real(0),    Term::real(0),   Term::real(-0.05),
                                Term::real(0.05), Term::real(0.05)};
  EXPECT_THROW(bottom->function(negative), BuiltinError);
  engine::Engine e;
  std::vector<Term> symbol = negative;
  symbol[0] = e.symbol("b1");
  EXPECT_THROW(bottom->function(symbol), BuiltinError);
}

TEST(GeometryBuiltins, ARuleDerivesOnFromFootprintsAndHeights) {
  engine::Engine e;
  add_geometry(e.builtins());
  using engine::ev;
  using engine::Expr;
  using engine::var;
  auto box = [](const char* p) {
    std::vector<engine::PatternArg> args = {var(std::string(p))};
    for (const char* f : {"x", "y", "z", "qw", "qx", "qy", "qz", "ex", "ey", "ez"}) {
      args.push_back(var(std::string(p) + f));
    }
    return args;
  };
  auto fp = [](const std::string& p) {
    std::vector<Expr> out;
    for (const char* f : {"x", "y", "qw", "qx", "qy", "qz", "ex", "ey", "ez"}) {
      out.push_back(ev(p + f));
    }
    return out;
  };
  std::vector<Expr> overlap_args = fp("A");
  for (Expr& x : fp("B")) overlap_args.push_back(x);
  auto vertical = [](const std::string& p) {
    std::vector<Expr> out;
    for (const char* f : {"z", "qw", "qx", "qy", "qz", "ex", "ey", "ez"}) out.push_back(ev(p + f));
    return out;
  };
  e.add_rule(engine::RuleBuilder("on")
                 .when("box", box("A"))
                 .when("box", box("B"))
                 .test(Expr::call("!=", {ev("A"), ev("B")}))
                 .test(Expr::call("footprint_overlap", overlap_args) > 0.2)
                 .test(Expr::call("abs", {Expr::call("box_bottom", vertical("A")) -
                                          Expr::call("box_top", vertical("B"))}) < 0.01)
                 .then("on", {var("A"), var("B")}));
  e.assert_fact(e.parse_atom("box(b1, 0.0, 0.0, 0.025, 1, 0, 0, 0, 0.05, 0.05, 0.05)"));
  e.assert_fact(e.parse_atom("box(b2, 0.01, 0.0, 0.075, 1, 0, 0, 0, 0.05, 0.05, 0.05)"));
  EXPECT_TRUE(e.holds(e.parse_atom("on(b2, b1)")));
  EXPECT_FALSE(e.holds(e.parse_atom("on(b1, b2)")));
}

}  // namespace
}  // namespace scenekb::kb
