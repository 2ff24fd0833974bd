// Join order follows the KB: the planner joins the pattern expected to walk the fewest facts
// next, measured on the KB when the plan is made, and plans again when a predicate doubles or
// halves. The facts found never depend on the order; the work does.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::in_facts;

EngineOptions never_replanning() {
  EngineOptions o;
  o.replan_min_facts = std::numeric_limits<std::size_t>::max();
  return o;
}

// hit(?c): a probe for a kind, and an object of that kind that is rare. Every object is a
// cube, so the key `kind(?c, ?t)` selects them all; `rare(?c)` holds for two.
Rule hit_rule() {
  return RuleBuilder("hit")
      .when("probe", {var("T")})
      .when("kind", {var("C"), var("T")})
      .when("rare", {var("C")})
      .then("hit", {var("C")});
}

void load_objects(Engine& e, int n) {
  Batch batch;
  for (int i = 0; i < n; ++i) {
    batch.assert_fact(e.parse_atom("kind(o" + std::to_string(i) + ", cube)"));
  }
  batch.assert_fact(e.parse_atom("rare(o3)"));
  batch.assert_fact(e.parse_atom("rare(o7)"));
  e.apply(batch);
}

TEST(JoinOrder, AKeyThatSelectsEveryFactGivesWayToASmallPredicateOnceTheKbHasGrown) {
  Engine adaptive;
  Engine fixed(never_replanning());
  std::uint64_t probing[2] = {};  // candidates examined because of the probe
  int k = 0;
  for (Engine* e : {&adaptive, &fixed}) {
    e->add_rule(hit_rule());  // planned in an empty KB: `kind` has the known argument
    load_objects(*e, 1000);
    const RuleId hit = *e->find_rule("hit");
    const std::uint64_t before = e->stats(hit).candidates;
    e->assert_fact(e->parse_atom("probe(cube)"));
    probing[k++] = e->stats(hit).candidates - before;
  }
  EXPECT_EQ(in_facts(adaptive), in_facts(fixed));
  EXPECT_TRUE(adaptive.holds(adaptive.parse_atom("hit(o3)")));
  EXPECT_TRUE(adaptive.holds(adaptive.parse_atom("hit(o7)")));
  EXPECT_EQ(fixed.stats(*fixed.find_rule("hit")).plans, 1U);
  EXPECT_GT(adaptive.stats(*adaptive.find_rule("hit")).plans, 1U);
  EXPECT_GE(probing[1], 1000U);  // the fixed plan walks every cube
  EXPECT_LT(probing[0], 20U);    // the new one walks `rare`, then looks each kind up
}

TEST(JoinOrder, ARuleAddedToAFullKbIsPlannedForItsSizes) {
  Engine e(never_replanning());
  load_objects(e, 1000);
  e.add_rule(hit_rule());
  const std::uint64_t before = e.stats(*e.find_rule("hit")).candidates;
  e.assert_fact(e.parse_atom("probe(cube)"));
  EXPECT_EQ(e.facts(*e.find_predicate("hit")).size(), 2U);
  EXPECT_LT(e.stats(*e.find_rule("hit")).candidates - before, 20U);
}

TEST(JoinOrder, AConstantKeyIsMeasuredByItsOwnBucketNotTheAverage) {
  // tag(?c, ?t) selects 10 objects per tag; kind(?c, unknown) one, though `kind` has 1000
  // facts of two kinds (an average of 500 per key).
  Engine e(never_replanning());
  Batch batch;
  for (int i = 0; i < 1000; ++i) {
    const std::string o = "o" + std::to_string(i);
    batch.assert_fact(e.parse_atom("tag(" + o + ", t" + std::to_string(i % 100) + ")"));
    batch.assert_fact(e.parse_atom("kind(" + o + ", " + (i == 42 ? "unknown" : "cube") + ")"));
  }
  e.apply(batch);
  e.add_rule(RuleBuilder("lost")
                 .when("probe", {var("T")})
                 .when("tag", {var("C"), var("T")})
                 .when("kind", {var("C"), sym("unknown")})
                 .then("lost", {var("C")}));
  const std::uint64_t before = e.stats(*e.find_rule("lost")).candidates;
  e.assert_fact(e.parse_atom("probe(t42)"));
  EXPECT_TRUE(e.holds(e.parse_atom("lost(o42)")));
  EXPECT_LT(e.stats(*e.find_rule("lost")).candidates - before, 5U);
}

TEST(JoinOrder, TheSameOperationsGiveTheSameChangeSetsInTheSameOrder) {
  auto run = [] {
    Engine e;
    e.add_rule(hit_rule());
    std::vector<std::string> seen;
    for (int round = 0; round < 3; ++round) {
      load_objects(e, 300 * (round + 1));
      for (const char* probe : {"probe(cube)", "probe(cone)"}) {
        for (Change c : e.assert_fact(e.parse_atom(probe))) {
          seen.push_back((c.in ? "+" : "-") + e.format(c.atom));
        }
      }
      e.retract_fact(e.parse_atom("probe(cube)"));
    }
    return seen;
  };
  const std::vector<std::string> first = run();
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, run());
}

}  // namespace
}  // namespace scenekb::engine
