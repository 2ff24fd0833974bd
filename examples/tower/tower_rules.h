// A block tower's relations written as plain pairwise rules over block poses, in C++: the
// demo, the engine's tower tests and its benchmark share them. Blocks are cubes of side kSide;
// pose(B, X, Y, Z) gives the centre of the bottom face, the table is at z = 0.
#pragma once

#include <string>

#include "scenekb/engine/engine.h"

namespace scenekb::engine::examples {

inline constexpr double kSide = 0.05;
inline constexpr double kTolerance = 0.01;
inline constexpr double kNearMaxGap = 0.02;

/// onTable, on, near and stable (recursive): the relations, as plain pairwise joins.
inline void add_relation_rules(Engine& engine) {
  engine.declare_functional("pose", 4, 1);
  Expr xa = ev("XA"), ya = ev("YA"), za = ev("ZA");
  Expr xb = ev("XB"), yb = ev("YB"), zb = ev("ZB");
  engine.add_rule(RuleBuilder("on_table")
                      .when("pose", {var("B"), any(), any(), var("Z")})
                      .test(Expr::call("abs", {ev("Z")}) < kTolerance)
                      .then("onTable", {var("B")}));
  engine.add_rule(RuleBuilder("on_top_of")
                      .when("pose", {var("A"), var("XA"), var("YA"), var("ZA")})
                      .when("pose", {var("B"), var("XB"), var("YB"), var("ZB")})
                      .test(not_equal(ev("A"), ev("B")))
                      .test(Expr::call("abs", {za - zb - kSide}) < kTolerance)
                      .test(Expr::call("abs", {xa - xb}) < kSide)
                      .test(Expr::call("abs", {ya - yb}) < kSide)
                      .then("on", {var("A"), var("B")}));
  engine.add_rule(RuleBuilder("near_by")
                      .when("pose", {var("A"), var("XA"), var("YA"), var("ZA")})
                      .when("pose", {var("B"), var("XB"), var("YB"), var("ZB")})
                      .test(not_equal(ev("A"), ev("B")))
                      .test(Expr::call("abs", {za - zb}) < kTolerance)
                      .test(Expr::call("hypot", {xa - xb, ya - yb}) < kSide + kNearMaxGap)
                      .then("near", {var("A"), var("B")}));
  engine.add_rule(
      RuleBuilder("stable_on_table").when("onTable", {var("B")}).then("stable", {var("B")}));
  engine.add_rule(RuleBuilder("stable_on_stable")
                      .when("on", {var("A"), var("B")})
                      .when("stable", {var("B")})
                      .then("stable", {var("A")}));
}

/// covered and expected_visible (negation): what perception should be able to see.
inline void add_visibility_rules(Engine& engine) {
  engine.add_rule(
      RuleBuilder("covered_by").when("on", {any(), var("B")}).then("covered", {var("B")}));
  engine.add_rule(RuleBuilder("visible_unless_covered")
                      .when("block", {var("B")})
                      .unless("covered", {var("B")})
                      .then("expected_visible", {var("B")}));
}

inline void add_tower_rules(Engine& engine) {
  add_relation_rules(engine);
  add_visibility_rules(engine);
}

inline Atom block(Engine& engine, const std::string& name) {
  return {engine.predicate("block", 1), {engine.symbol(name)}};
}

inline Atom pose(Engine& engine, const std::string& name, double x, double y, double z) {
  return {engine.predicate("pose", 4),
          {engine.symbol(name), Term::real(x), Term::real(y), Term::real(z)}};
}

/// Asserts block(name) and its pose in one batch.
inline ChangeSet place(Engine& engine, const std::string& name, double x, double y, double z) {
  Batch batch;
  batch.assert_fact(block(engine, name)).assert_fact(pose(engine, name, x, y, z));
  return engine.apply(batch);
}

}  // namespace scenekb::engine::examples
