// Grid scans: tests that bound two joined arguments over a constant width (`abs(?xa - ?xb) <
// r` and the same in y) let the join visit the grid cells around the point, where one ordered
// index walks a strip across the whole KB. The results must be those of a full scan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::in_facts;

// A 40 x 40 field of points 0.1 apart, one at a time.
Engine field(std::size_t range_scan_min_facts, const Rule& rule) {
  Engine engine = testing::engine_scanning_ranges_from(range_scan_min_facts);
  engine.add_rule(rule);
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      engine.assert_fact(engine.parse_atom("p(n" + std::to_string(i) + "_" + std::to_string(j) +
                                           ", " + std::to_string(i * 0.1) + ", " +
                                           std::to_string(j * 0.1) + ")"));
    }
  }
  return engine;
}

Rule near_rule(Expr y_test) {
  return RuleBuilder("near")
      .when("p", {var("A"), var("XA"), var("YA")})
      .when("p", {var("B"), var("XB"), var("YB")})
      .test(not_equal(ev("A"), ev("B")))
      .test(Expr::call("abs", {ev("XA") - ev("XB")}) < 0.15)
      .test(std::move(y_test))
      .then("near", {var("A"), var("B")});
}

Expr y_band() { return Expr::call("abs", {ev("YA") - ev("YB")}) < 0.15; }
// The same condition (the field is narrower than pi) in a form no band is read from: only x
// bounds the scan (a strip).
Expr y_unbanded() { return Expr::call("cos", {ev("YA") - ev("YB")}) > std::cos(0.15); }

TEST(GridScan, TwoBandsGiveTheFactsOfAFullScanWalkingOnlyTheCellsAroundThePoint) {
  Engine grid = field(0, near_rule(y_band()));
  Engine strip = field(0, near_rule(y_unbanded()));
  Engine full = field(1'000'000, near_rule(y_band()));
  EXPECT_EQ(in_facts(grid), in_facts(full));
  EXPECT_EQ(in_facts(strip), in_facts(full));
  // Each point is near its 8 neighbours, fewer at the edges: both ways along the 2 * 39 * 40
  // rows and columns and the 2 * 39 * 39 diagonals.
  EXPECT_EQ(grid.facts(*grid.find_predicate("near")).size(), 4U * 39 * 40 + 4U * 39 * 39);
  const std::uint64_t g = grid.stats(*grid.find_rule("near")).candidates;
  const std::uint64_t s = strip.stats(*strip.find_rule("near")).candidates;
  // A strip holds 3 columns of 40 points; the cells around a point, 9 points.
  EXPECT_LT(g * 3, s);
}

TEST(GridScan, FactsWithoutACellAreStillTried) {
  Engine grid = field(0, near_rule(y_band()));
  Engine full = field(1'000'000, near_rule(y_band()));
  for (Engine* e : {&grid, &full}) {
    // Too far out to number a cell, yet near each other; and a symbol, which the test rejects
    // with a runtime issue.
    e->assert_fact(e->parse_atom("p(far, 1e300, 0.0)"));
    e->assert_fact(e->parse_atom("p(farther, 1e300, 0.05)"));
    e->assert_fact(e->parse_atom("p(odd, here, 0.0)"));
  }
  EXPECT_EQ(in_facts(grid), in_facts(full));
  EXPECT_TRUE(grid.holds(grid.parse_atom("near(far, farther)")));
  EXPECT_FALSE(grid.runtime_issues().empty());
}

TEST(GridScan, FactsThatMoveChangeCells) {
  Engine grid = field(0, near_rule(y_band()));
  grid.retract_fact(grid.parse_atom("p(n5_5, 0.5, 0.5)"));
  grid.assert_fact(grid.parse_atom("p(n5_5, 2.0, 2.05)"));
  EXPECT_FALSE(grid.holds(grid.parse_atom("near(n5_5, n5_6)")));
  EXPECT_TRUE(grid.holds(grid.parse_atom("near(n5_5, n20_20)")));
  EXPECT_TRUE(grid.holds(grid.parse_atom("near(n20_21, n5_5)")));
}

TEST(GridScan, AFactTheTestsAcceptOnlyThroughRoundingIsStillScanned) {
  // As in band_test: |-99999999.75 - 0.250000007| rounds to exactly 1e8.
  Rule wide = RuleBuilder("wide")
                  .when("p", {var("A"), var("XA"), var("YA")})
                  .when("p", {var("B"), var("XB"), var("YB")})
                  .test(Expr::call("abs", {ev("XA") - ev("XB")}) <= 1e8)
                  .test(Expr::call("abs", {ev("YA") - ev("YB")}) <= 1e8)
                  .then("wide", {var("A"), var("B")});
  Engine e = testing::engine_scanning_ranges_from(0);
  e.add_rule(wide);
  const PredicateId p = e.predicate("p", 3);
  e.assert_fact(Atom{p, {e.symbol("b"), Term::real(0.250000007), Term::real(0)}});
  e.assert_fact(Atom{p, {e.symbol("a"), Term::real(-99999999.75), Term::real(0)}});
  EXPECT_TRUE(e.holds(e.parse_atom("wide(a, b)")));
  EXPECT_TRUE(e.holds(e.parse_atom("wide(b, a)")));
}

// v(?x + ?x2, ?y + ?y2) for close pairs: the join derives facts into the very grid it walks.
Engine sums(std::size_t range_scan_min_facts) {
  Engine engine = testing::engine_scanning_ranges_from(range_scan_min_facts);
  engine.add_rule(RuleBuilder("sum_of_close")
                      .when("v", {var("X"), var("Y")})
                      .when("v", {var("X2"), var("Y2")})
                      .test(Expr::call("abs", {ev("X") - ev("X2")}) < 1.5)
                      .test(Expr::call("abs", {ev("Y") - ev("Y2")}) < 1.5)
                      .let("Z", ev("X") + ev("X2"))
                      .let("W", ev("Y") + ev("Y2"))
                      .test(ev("Z") < 40.0)
                      .then("v", {var("Z"), var("W")}));
  engine.add_rule(
      RuleBuilder("seeded").when("seed", {var("X"), var("Y")}).then("v", {var("X"), var("Y")}));
  engine.assert_fact(engine.parse_atom("seed(1, 1)"));
  engine.assert_fact(engine.parse_atom("seed(2, 1)"));
  return engine;
}

TEST(GridScan, DerivingIntoTheGridBeingWalkedLosesNothing) {
  Engine grid = sums(0);
  Engine full = sums(1'000'000);
  EXPECT_EQ(in_facts(grid), in_facts(full));
  EXPECT_GT(grid.facts(*grid.find_predicate("v")).size(), 10U);
}

TEST(GridScan, AQueryScansTheGridARuleMade) {
  Engine grid = field(0, near_rule(y_band()));
  const std::vector<Literal> close_to_n3_4 = {
      Literal::positive({"p", {sym("n3_4"), var("XA"), var("YA")}, {}}),
      Literal::positive({"p", {var("B"), var("XB"), var("YB")}, {}}),
      Literal::test(Expr::call("abs", {ev("XA") - ev("XB")}) < 0.15),
      Literal::test(Expr::call("abs", {ev("YA") - ev("YB")}) < 0.15)};
  EXPECT_EQ(grid.query(close_to_n3_4).size(), 9U);  // itself and its 8 neighbours
}

// A query's rectangle can be far wider than the cells a rule made its grid with (1e-12 here,
// 0.25 there): about 10^11 cells a side. It must fall back to the strip, not count cells (the
// product of the sides overflowed, and the scan walked them all; found by a hostile test).
TEST(GridScan, AQueryMuchWiderThanTheCellsFallsBackToTheStrip) {
  Engine e;
  e.add_rule(RuleBuilder("same")
                 .when("p", {var("A"), var("XA"), var("YA")})
                 .when("p", {var("B"), var("XB"), var("YB")})
                 .test(Expr::call("abs", {ev("XA") - ev("XB")}) < 1e-12)
                 .test(Expr::call("abs", {ev("YA") - ev("YB")}) < 1e-12)
                 .then("same", {var("A"), var("B")}));
  for (int i = 0; i < 8; ++i) {
    e.assert_fact(
        e.parse_atom("p(n" + std::to_string(i) + ", " + std::to_string(i * 10) + ".0, 0.0)"));
  }
  const std::vector<Literal> around_n0 = {
      Literal::positive({"p", {sym("n0"), var("XA"), var("YA")}, {}}),
      Literal::positive({"p", {var("B"), var("XB"), var("YB")}, {}}),
      Literal::test(Expr::call("abs", {ev("XA") - ev("XB")}) < 0.25),
      Literal::test(Expr::call("abs", {ev("YA") - ev("YB")}) < 0.25)};
  EXPECT_EQ(e.query(around_n0).size(), 1U);
}

}  // namespace
}  // namespace scenekb::engine
