// Band scans: a test that bounds a joined argument lets the join walk an ordered index range.
// The results must be those of a full scan; only the work differs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::in_facts;

Engine line_of_points(std::size_t range_scan_min_facts, const Rule& rule) {
  Engine engine = testing::engine_scanning_ranges_from(range_scan_min_facts);
  engine.add_rule(rule);
  for (int i = 0; i < 200; ++i) {
    engine.assert_fact(
        engine.parse_atom("p(n" + std::to_string(i) + ", " + std::to_string(i * 0.1) + ")"));
  }
  return engine;
}

Rule near_rule() {
  return RuleBuilder("near")
      .when("p", {var("A"), var("XA")})
      .when("p", {var("B"), var("XB")})
      .test(not_equal(ev("A"), ev("B")))
      .test(Expr::call("abs", {ev("XA") - ev("XB")}) < 0.15)
      .then("near", {var("A"), var("B")});
}

TEST(BandScan, AnAbsoluteDifferenceTestGivesTheSameFactsWithFarFewerCandidates) {
  Engine banded = line_of_points(0, near_rule());
  Engine full = line_of_points(1'000'000, near_rule());
  EXPECT_EQ(in_facts(banded), in_facts(full));
  EXPECT_EQ(banded.facts(*banded.find_predicate("near")).size(), 2U * 199U);
  const RuleId id = *banded.find_rule("near");
  EXPECT_LT(banded.stats(id).candidates * 10, full.stats(id).candidates);
}

TEST(BandScan, OneSidedAndHypotBoundsAreUsedToo) {
  Rule r = RuleBuilder("ahead")
               .when("p", {var("A"), var("XA")})
               .when("p", {var("B"), var("XB")})
               .test(ev("XB") > ev("XA") + 19.0)
               .test(Expr::call("hypot", {ev("XA") - ev("XB"), 0.0}) < 19.25)
               .then("ahead", {var("A"), var("B")});
  Engine banded = line_of_points(0, r);
  Engine full = line_of_points(1'000'000, r);
  EXPECT_EQ(in_facts(banded), in_facts(full));
  EXPECT_FALSE(banded.facts(*banded.find_predicate("ahead")).empty());
  const RuleId id = *banded.find_rule("ahead");
  EXPECT_LT(banded.stats(id).candidates * 10, full.stats(id).candidates);
}

TEST(BandScan, FactsWithASymbolWhereANumberIsBoundedAreStillTriedAndReported) {
  Engine banded = line_of_points(0, near_rule());
  banded.assert_fact(banded.parse_atom("p(odd, here)"));
  EXPECT_FALSE(banded.runtime_issues().empty());
  EXPECT_THAT(banded.runtime_issues()[0].message, ::testing::HasSubstr("a symbol where a number"));
}

TEST(BandScan, RetractedFactsLeaveTheRange) {
  Engine banded = line_of_points(0, near_rule());
  banded.retract_fact(banded.parse_atom("p(n1, 0.1)"));
  EXPECT_FALSE(banded.holds(banded.parse_atom("near(n0, n1)")));
  banded.assert_fact(banded.parse_atom("p(extra, 0.12)"));
  EXPECT_TRUE(banded.holds(banded.parse_atom("near(n0, extra)")));
  EXPECT_TRUE(banded.holds(banded.parse_atom("near(extra, n2)")));
  EXPECT_FALSE(banded.holds(banded.parse_atom("near(extra, n3)")));
}

// |-99999999.75 - 0.250000007| is 100000000.000000007, which rounds to exactly 1e8: the test
// `<= 1e8` holds. The band's bound for ?xb, -99999999.75 + 1e8 = 0.25, is off by more than a
// margin relative to 0.25 would cover (found by a hostile differential test).
TEST(BandScan, AFactTheTestAcceptsOnlyThroughRoundingIsStillScanned) {
  Rule wide = RuleBuilder("wide")
                  .when("p", {var("A"), var("XA")})
                  .when("p", {var("B"), var("XB")})
                  .test(Expr::call("abs", {ev("XA") - ev("XB")}) <= 1e8)
                  .then("wide", {var("A"), var("B")});
  for (std::size_t min_facts : {std::size_t{0}, std::size_t{1'000'000}}) {
    Engine e = testing::engine_scanning_ranges_from(min_facts);
    e.add_rule(wide);
    e.assert_fact(Atom{e.predicate("p", 2), {e.symbol("b"), Term::real(0.250000007)}});
    e.assert_fact(Atom{e.predicate("p", 2), {e.symbol("a"), Term::real(-99999999.75)}});
    EXPECT_TRUE(e.holds(e.parse_atom("wide(a, b)"))) << "range_scan_min_facts " << min_facts;
    EXPECT_TRUE(e.holds(e.parse_atom("wide(b, a)"))) << "range_scan_min_facts " << min_facts;
  }
}

// v(?z) :- v(?x), v(?y), |?x - ?y| < 1.5, ?z = ?x + ?y, ?z < 60: the join over v derives new
// v facts, which go into the very range index the join is walking. v starts from seed.
Engine sums(std::size_t range_scan_min_facts) {
  Engine engine = testing::engine_scanning_ranges_from(range_scan_min_facts);
  engine.add_rule(RuleBuilder("sum_of_close")
                      .when("v", {var("X")})
                      .when("v", {var("Y")})
                      .test(Expr::call("abs", {ev("X") - ev("Y")}) < 1.5)
                      .let("Z", ev("X") + ev("Y"))
                      .test(ev("Z") < 60.0)
                      .then("v", {var("Z")}));
  engine.add_rule(RuleBuilder("seeded").when("seed", {var("X")}).then("v", {var("X")}));
  engine.assert_fact(engine.parse_atom("seed(1)"));
  engine.assert_fact(engine.parse_atom("seed(2)"));
  return engine;
}

TEST(BandScan, DerivingIntoTheIndexBeingWalkedLosesNothing) {
  Engine banded = sums(0);
  Engine full = sums(1'000'000);
  EXPECT_EQ(in_facts(banded), in_facts(full));
  // 1, 2, 3 (=1+2), 4 (=2+2), then each close pair keeps adding up to below 60.
  EXPECT_GT(banded.facts(*banded.find_predicate("v")).size(), 10U);
  EXPECT_TRUE(banded.holds(banded.parse_atom("v(4)")));
}

}  // namespace
}  // namespace scenekb::engine
