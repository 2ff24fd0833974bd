// Aggregates under truth maintenance: count, sum, min, max, argmin, argmax over the solutions
// of a conjunction, recomputed as their solutions come and go.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <optional>
#include <random>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;
using testing::in_facts;

Literal pattern(std::string predicate, std::vector<PatternArg> args) {
  return Literal::positive({std::move(predicate), std::move(args), {}});
}

Aggregate over(Aggregate::Op op, std::vector<Literal> body, std::optional<Expr> value = {},
               std::string witness = {}) {
  Aggregate a;
  a.op = op;
  a.body = std::move(body);
  a.value = std::move(value);
  a.witness = std::move(witness);
  return a;
}

// nearest(?D, ?O): the candidate ?O of detection ?D at the least distance.
Rule nearest_rule() {
  return RuleBuilder("nearest")
      .aggregate("O",
                 over(Aggregate::Op::kArgMin,
                      {pattern("candidate", {var("D"), var("C"), var("Dist")})}, ev("Dist"), "C"))
      .then("nearest", {var("D"), var("O")});
}

class AggregateTest : public ::testing::Test {
 protected:
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(AggregateTest, CountFollowsItsSolutionsAsTheyComeAndGo) {
  engine.add_rule(
      RuleBuilder("load")
          .aggregate("N", over(Aggregate::Op::kCount, {pattern("on", {var("X"), var("B")})}))
          .then("load", {var("B"), var("N")}));
  engine.assert_fact(a("on(b2, b1)"));
  EXPECT_TRUE(engine.holds(a("load(b1, 1)")));
  ChangeSet cs = engine.assert_fact(a("on(b3, b1)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"+on(b3, b1)", "-load(b1, 1)", "+load(b1, 2)"}));
  cs = engine.retract_fact(a("on(b2, b1)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-on(b2, b1)", "-load(b1, 2)", "+load(b1, 1)"}));
  cs = engine.retract_fact(a("on(b3, b1)"));
  // No solution and nothing else binding ?B: no group, so no result.
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-on(b3, b1)", "-load(b1, 1)"}));
}

TEST_F(AggregateTest, ACountOverAGroupTheRuleBindsIsZeroWhenTheGroupHasNoSolution) {
  // block(?B) binds the group: every block has a load, 0 included.
  engine.add_rule(
      RuleBuilder("load")
          .when("block", {var("B")})
          .aggregate("N", over(Aggregate::Op::kCount, {pattern("on", {any(), var("B")})}))
          .then("load", {var("B"), var("N")}));
  engine.assert_fact(a("block(b1)"));
  EXPECT_TRUE(engine.holds(a("load(b1, 0)")));
  ChangeSet cs = engine.assert_fact(a("on(b2, b1)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"+on(b2, b1)", "-load(b1, 0)", "+load(b1, 1)"}));
  cs = engine.retract_fact(a("on(b2, b1)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-on(b2, b1)", "-load(b1, 1)", "+load(b1, 0)"}));
  cs = engine.retract_fact(a("block(b1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-block(b1)", "-load(b1, 0)"}));
}

TEST_F(AggregateTest, TwoEmptyCountsOfOneRuleAreBothZero) {
  engine.add_rule(
      RuleBuilder("degree")
          .when("block", {var("B")})
          .aggregate("Up", over(Aggregate::Op::kCount, {pattern("on", {any(), var("B")})}))
          .aggregate("Down",
                     over(Aggregate::Op::kSum,
                          {pattern("on", {var("B"), var("X")}), pattern("w", {var("X"), var("V")})},
                          ev("V")))
          .then("degree", {var("B"), var("Up"), var("Down")}));
  engine.assert_fact(a("block(b1)"));
  EXPECT_TRUE(engine.holds(a("degree(b1, 0, 0)")));
  engine.assert_fact(a("on(b1, t)"));
  engine.assert_fact(a("w(t, 7)"));
  EXPECT_TRUE(engine.holds(a("degree(b1, 0, 7)")));
  engine.assert_fact(a("on(b2, b1)"));
  EXPECT_TRUE(engine.holds(a("degree(b1, 1, 7)")));
  EXPECT_FALSE(engine.holds(a("degree(b1, 0, 7)")));
}

TEST_F(AggregateTest, AMinimumOfAGroupWithNoSolutionStillHasNoValue) {
  engine.add_rule(
      RuleBuilder("lowest")
          .when("block", {var("B")})
          .aggregate("Z", over(Aggregate::Op::kMin, {pattern("z", {var("B"), var("V")})}, ev("V")))
          .then("lowest", {var("B"), var("Z")}));
  engine.assert_fact(a("block(b1)"));
  EXPECT_EQ(in_facts(engine), (std::set<std::string>{"block(b1)"}));
}

TEST_F(AggregateTest, AWildcardTellsTwoSolutionsApart) {
  engine.add_rule(
      RuleBuilder("load")
          .aggregate("N", over(Aggregate::Op::kCount, {pattern("on", {any(), var("B")})}))
          .then("load", {var("B"), var("N")}));
  engine.assert_fact(a("on(b2, b1)"));
  engine.assert_fact(a("on(b3, b1)"));
  EXPECT_TRUE(engine.holds(a("load(b1, 2)")));
}

TEST_F(AggregateTest, AResultThatStaysTheSameIsNotReportedAsAChange) {
  engine.add_rule(
      RuleBuilder("lowest")
          .aggregate("Z", over(Aggregate::Op::kMin, {pattern("z", {var("B"), var("V")})}, ev("V")))
          .then("lowest", {var("Z")}));
  engine.assert_fact(a("z(b1, 0.0)"));
  ChangeSet cs = engine.assert_fact(a("z(b2, 0.05)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"+z(b2, 0.05)"}));
  EXPECT_TRUE(engine.holds(a("lowest(0.0)")));
  // ... but its justification now lists the new solution too.
  EXPECT_THAT(engine.explain(*engine.find(a("lowest(0.0)"))).to_string(),
              ::testing::HasSubstr("over 2 solutions"));
}

TEST_F(AggregateTest, ArgminPicksTheNearestAndBreaksTiesByTheWitnessNotByArrival) {
  const Rule nearest = nearest_rule();
  engine.add_rule(nearest);
  engine.assert_fact(a("candidate(d1, obj9, 0.02)"));
  engine.assert_fact(a("candidate(d1, obj2, 0.02)"));
  engine.assert_fact(a("candidate(d1, obj5, 0.04)"));
  EXPECT_TRUE(engine.holds(a("nearest(d1, obj2)")));
  Engine other;
  other.add_rule(nearest);
  other.assert_fact(other.parse_atom("candidate(d1, obj5, 0.04)"));
  other.assert_fact(other.parse_atom("candidate(d1, obj2, 0.02)"));
  other.assert_fact(other.parse_atom("candidate(d1, obj9, 0.02)"));
  EXPECT_TRUE(other.holds(other.parse_atom("nearest(d1, obj2)")));
  engine.assert_fact(a("candidate(d1, obj7, 0.01)"));
  EXPECT_THAT(in_facts(engine), ::testing::Contains("nearest(d1, obj7)"));
  EXPECT_FALSE(engine.holds(a("nearest(d1, obj2)")));
}

TEST_F(AggregateTest, ArgmaxSumAndMaxOverSymbolsAndMixedNumbers) {
  engine.add_rule(RuleBuilder("heaviest")
                      .aggregate("B", over(Aggregate::Op::kArgMax,
                                           {pattern("weight", {var("X"), var("W")})}, ev("W"), "X"))
                      .then("heaviest", {var("B")}));
  engine.add_rule(RuleBuilder("total")
                      .aggregate("S", over(Aggregate::Op::kSum,
                                           {pattern("weight", {var("X"), var("W")})}, ev("W")))
                      .then("total", {var("S")}));
  engine.add_rule(RuleBuilder("last_name")
                      .aggregate("L", over(Aggregate::Op::kMax,
                                           {pattern("weight", {var("X"), any()})}, ev("X")))
                      .then("last_name", {var("L")}));
  engine.assert_fact(a("weight(a, 2)"));
  engine.assert_fact(a("weight(b, 3)"));
  EXPECT_TRUE(engine.holds(a("total(5)")));  // integers stay integers
  engine.assert_fact(a("weight(c, 0.5)"));
  EXPECT_TRUE(engine.holds(a("total(5.5)")));
  EXPECT_TRUE(engine.holds(a("heaviest(b)")));
  EXPECT_TRUE(engine.holds(a("last_name(c)")));  // symbols by spelling
}

TEST_F(AggregateTest, TwoSolutionsWithTheSameValueBothCount) {
  engine.add_rule(RuleBuilder("total")
                      .aggregate("S", over(Aggregate::Op::kSum,
                                           {pattern("weight", {var("X"), var("W")})}, ev("W")))
                      .then("total", {var("S")}));
  engine.assert_fact(a("weight(a, 1)"));
  engine.assert_fact(a("weight(b, 1)"));
  EXPECT_TRUE(engine.holds(a("total(2)")));
}

TEST_F(AggregateTest, IntegerSumsAreExactAndBecomeADoubleOnlyWhenTheyDoNotFit) {
  engine.add_rule(RuleBuilder("total")
                      .aggregate("S", over(Aggregate::Op::kSum,
                                           {pattern("w", {var("G"), any(), var("X")})}, ev("X")))
                      .then("total", {var("G"), var("S")}));
  engine.assert_fact(a("w(g1, a, 9223372036854775807)"));
  engine.assert_fact(a("w(g1, b, 1)"));
  engine.assert_fact(a("w(g3, a, -9223372036854775808)"));
  engine.assert_fact(a("w(g3, b, -1)"));
  engine.assert_fact(a("w(g3, c, 9223372036854775807)"));
  EXPECT_TRUE(engine.holds(a("total(g3, -2)")));  // overflows on the way, fits at the end
  EXPECT_TRUE(engine.holds(engine.parse_atom("total(g1, 9.223372036854775808e18)")));
}

TEST_F(AggregateTest, EqualIntegerAndDoubleValuesAreATieBrokenByTheWitness) {
  engine.add_rule(RuleBuilder("lowest")
                      .aggregate("O", over(Aggregate::Op::kArgMin,
                                           {pattern("v", {var("C"), var("X")})}, ev("X"), "C"))
                      .then("lowest", {var("O")}));
  engine.add_rule(RuleBuilder("highest")
                      .aggregate("O", over(Aggregate::Op::kArgMax,
                                           {pattern("v", {var("C"), var("X")})}, ev("X"), "C"))
                      .then("highest", {var("O")}));
  engine.assert_fact(a("v(a, 1.0)"));
  engine.assert_fact(a("v(b, 1)"));
  EXPECT_TRUE(engine.holds(a("lowest(a)")));
  EXPECT_TRUE(engine.holds(a("highest(a)")));
}

TEST_F(AggregateTest, MinOverSymbolsAndNumbersHasNoValueAndSaysWhy) {
  engine.add_rule(
      RuleBuilder("lowest")
          .aggregate("M", over(Aggregate::Op::kMin, {pattern("v", {any(), var("X")})}, ev("X")))
          .then("lowest", {var("M")}));
  engine.assert_fact(a("v(a, 3)"));
  engine.assert_fact(a("v(b, foo)"));
  EXPECT_FALSE(engine.holds(a("lowest(3)")));
  EXPECT_FALSE(engine.holds(a("lowest(foo)")));
  ASSERT_FALSE(engine.runtime_issues().empty());
  EXPECT_THAT(engine.runtime_issues().back().message, ::testing::HasSubstr("no order"));
  engine.retract_fact(a("v(b, foo)"));
  EXPECT_TRUE(engine.holds(a("lowest(3)")));
}

TEST_F(AggregateTest, AValueExpressionIsComputedPerSolution) {
  engine.add_rule(
      RuleBuilder("closest")
          .aggregate("D", over(Aggregate::Op::kMin, {pattern("at", {var("B"), var("X"), var("Y")})},
                               Expr::call("hypot", {ev("X"), ev("Y")})))
          .then("closest", {var("D")}));
  engine.assert_fact(a("at(b1, 3.0, 4.0)"));
  engine.assert_fact(a("at(b2, 6.0, 8.0)"));
  EXPECT_TRUE(engine.holds(a("closest(5.0)")));
}

TEST_F(AggregateTest, WhatFollowsFromAResultCascadesWhenTheResultChanges) {
  engine.add_rule(nearest_rule());
  engine.add_rule(
      RuleBuilder("claimed").when("nearest", {any(), var("O")}).then("claimed", {var("O")}));
  engine.assert_fact(a("candidate(d1, obj1, 0.02)"));
  engine.assert_fact(a("candidate(d1, obj2, 0.03)"));
  EXPECT_TRUE(engine.holds(a("claimed(obj1)")));
  ChangeSet cs = engine.retract_fact(a("candidate(d1, obj1, 0.02)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-candidate(d1, obj1, 0.02)", "-nearest(d1, obj1)",
                                   "-claimed(obj1)", "+nearest(d1, obj2)", "+claimed(obj2)"}));
}

TEST_F(AggregateTest, TheGroupIsWhatTheAggregateSharesWithTheRestOfTheRule) {
  // ?D is shared with the head: one result per detection; ?C and ?Dist are local.
  engine.add_rule(RuleBuilder("options")
                      .when("detection", {var("D")})
                      .aggregate("N", over(Aggregate::Op::kCount,
                                           {pattern("candidate", {var("D"), var("C"), any()})}))
                      .then("options", {var("D"), var("N")}));
  engine.assert_fact(a("detection(d1)"));
  engine.assert_fact(a("detection(d2)"));
  engine.assert_fact(a("candidate(d1, obj1, 0.1)"));
  engine.assert_fact(a("candidate(d1, obj2, 0.1)"));
  engine.assert_fact(a("candidate(d2, obj1, 0.1)"));
  engine.assert_fact(a("candidate(d3, obj1, 0.1)"));  // no detection(d3): no options(d3, _)
  EXPECT_EQ(in_facts(engine).count("options(d1, 2)"), 1U);
  EXPECT_EQ(in_facts(engine).count("options(d2, 1)"), 1U);
  EXPECT_FALSE(engine.holds(a("options(d3, 1)")));
}

TEST_F(AggregateTest, ExplainListsEverySolutionBestFirst) {
  engine.add_rule(nearest_rule());
  engine.assert_fact(a("candidate(d1, obj5, 0.04)"));
  engine.assert_fact(a("candidate(d1, obj2, 0.01)"));
  const std::string text = engine.explain(*engine.find(a("nearest(d1, obj2)"))).to_string();
  EXPECT_THAT(text, ::testing::HasSubstr(
                        "argmin(?C, ?Dist | candidate(?D, ?C, ?Dist)) = obj2  [rule nearest, "
                        "over 2 solutions] with ?D=d1"));
  const auto best = text.find("solution ?D=d1, ?C=obj2, ?Dist=0.01");
  const auto worse = text.find("solution ?D=d1, ?C=obj5, ?Dist=0.04");
  ASSERT_NE(best, std::string::npos) << text;
  ASSERT_NE(worse, std::string::npos) << text;
  EXPECT_LT(best, worse);
  EXPECT_THAT(text, ::testing::HasSubstr("candidate(d1, obj2, 0.01)  [premise]"));
}

TEST_F(AggregateTest, RemovingTheRuleTakesItsResultsAndAddingItBackRestoresThem) {
  RuleId id = engine
                  .add_rule(RuleBuilder("load")
                                .aggregate("N", over(Aggregate::Op::kCount,
                                                     {pattern("on", {var("X"), var("B")})}))
                                .then("load", {var("B"), var("N")}))
                  .id;
  engine.assert_fact(a("on(b2, b1)"));
  engine.remove_rule(id);
  EXPECT_EQ(in_facts(engine), (std::set<std::string>{"on(b2, b1)"}));
  engine.assert_fact(a("on(b3, b1)"));
  engine.add_rule(
      RuleBuilder("load")
          .aggregate("N", over(Aggregate::Op::kCount, {pattern("on", {var("X"), var("B")})}))
          .then("load", {var("B"), var("N")}));
  EXPECT_TRUE(engine.holds(a("load(b1, 2)")));
}

TEST_F(AggregateTest, AggregatingOverWhatTheRuleDerivesIsRecursionThroughAnAggregate) {
  EXPECT_THROW(engine.add_rule(
                   RuleBuilder("grow")
                       .aggregate("N", over(Aggregate::Op::kCount, {pattern("size", {var("X")})}))
                       .then("size", {var("N")})),
               StratificationError);
  EXPECT_TRUE(engine.rules().empty());
}

TEST_F(AggregateTest, MisformedAggregatesAreRuleErrors) {
  // The group ?B is used outside but bound inside only by a test.
  EXPECT_THROW(engine.add_rule(
                   RuleBuilder("bad")
                       .when("block", {var("B")})
                       .aggregate("N", over(Aggregate::Op::kCount,
                                            {pattern("on", {var("X"), any()}),
                                             Literal::test(Expr::call("!=", {ev("X"), ev("B")}))}))
                       .then("bad", {var("B"), var("N")})),
               RuleError);
  // The result inside itself.
  EXPECT_THROW(engine.add_rule(RuleBuilder("bad")
                                   .aggregate("N", over(Aggregate::Op::kCount,
                                                        {pattern("on", {var("N"), any()})}))
                                   .then("bad", {var("N")})),
               RuleError);
  // argmin without a witness; min without a value.
  EXPECT_THROW(
      engine.add_rule(RuleBuilder("bad")
                          .aggregate("N", over(Aggregate::Op::kArgMin,
                                               {pattern("on", {var("X"), var("Y")})}, ev("Y")))
                          .then("bad", {var("N")})),
      RuleError);
  EXPECT_THROW(engine.add_rule(RuleBuilder("bad")
                                   .aggregate("N", over(Aggregate::Op::kMin,
                                                        {pattern("on", {var("X"), var("Y")})}))
                                   .then("bad", {var("N")})),
               RuleError);
  // Nested.
  Aggregate inner = over(Aggregate::Op::kCount, {pattern("on", {var("X"), var("Y")})});
  Aggregate outer = over(Aggregate::Op::kCount, {Literal::aggregated("M", inner)});
  EXPECT_THROW(engine.add_rule(RuleBuilder("bad").aggregate("N", outer).then("bad", {var("N")})),
               RuleError);
  // In a query.
  EXPECT_THROW((void)engine.query({Literal::aggregated("N", inner)}), RuleError);
  EXPECT_TRUE(engine.rules().empty());
}

// The reference: the result of every aggregate recomputed from the premises, by brute force.
struct Reference {
  std::map<std::pair<int, int>, double> distance;  // (detection, object) -> distance
  std::map<int, int> kind;                         // object -> kind (functional)

  std::set<std::string> expected() const {
    std::set<std::string> out;
    for (const auto& [key, d] : distance) {
      out.insert("candidate(d" + std::to_string(key.first) + ", o" + std::to_string(key.second) +
                 ", " + std::to_string(d) + ")");
    }
    for (const auto& [o, k] : kind) {
      out.insert("kind(o" + std::to_string(o) + ", " + std::to_string(k) + ")");
    }
    std::map<int, std::vector<std::pair<double, std::string>>> per_detection;
    for (const auto& [key, d] : distance) {
      per_detection[key.first].emplace_back(d, "o" + std::to_string(key.second));
    }
    // Every object with a kind, and how many detections it is a candidate of: 0 included.
    for (const auto& [o, k] : kind) {
      long n = 0;
      for (const auto& [key, d] : distance) n += key.second == o ? 1 : 0;
      out.insert("sightings(o" + std::to_string(o) + ", " + std::to_string(n) + ")");
    }
    std::map<int, int> kind_count;
    for (const auto& [o, k] : kind) ++kind_count[k];
    for (const auto& [k, n] : kind_count) {
      out.insert("per_kind(" + std::to_string(k) + ", " + std::to_string(n) + ")");
    }
    for (auto& [det, options] : per_detection) {
      std::sort(options.begin(), options.end());
      const std::string d = "d" + std::to_string(det);
      out.insert("nearest(" + d + ", " + options.front().second + ")");
      out.insert("farthest_distance(" + d + ", " + std::to_string(options.back().first) + ")");
      // Known objects only: a join with the functional kind inside the aggregate.
      long known = 0;
      for (const auto& [dist, o] : options) {
        if (kind.count(std::stoi(o.substr(1))) > 0) ++known;
      }
      if (known > 0) out.insert("known_options(" + d + ", " + std::to_string(known) + ")");
    }
    return out;
  }
};

// Distances are small whole numbers written as doubles, which print exactly.
std::string candidate(const std::string& d, const std::string& o, int distance) {
  std::string text = "candidate(";
  text += d;
  text += ", ";
  text += o;
  text += ", ";
  text += std::to_string(distance);
  text += ".0)";
  return text;
}

TEST(AggregateProperty, EveryOperationAgreesWithABruteForceReference) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    Engine engine;
    engine.declare_functional("kind", 2, 1);
    engine.add_rule(RuleBuilder("nearest")
                        .aggregate("O", over(Aggregate::Op::kArgMin,
                                             {pattern("candidate", {var("D"), var("C"), var("X")})},
                                             ev("X"), "C"))
                        .then("nearest", {var("D"), var("O")}));
    engine.add_rule(
        RuleBuilder("farthest_distance")
            .aggregate("M", over(Aggregate::Op::kMax,
                                 {pattern("candidate", {var("D"), any(), var("X")})}, ev("X")))
            .then("farthest_distance", {var("D"), var("M")}));
    engine.add_rule(RuleBuilder("known_options")
                        .aggregate("N", over(Aggregate::Op::kCount,
                                             {pattern("candidate", {var("D"), var("C"), any()}),
                                              pattern("kind", {var("C"), any()})}))
                        .then("known_options", {var("D"), var("N")}));
    engine.add_rule(
        RuleBuilder("per_kind")
            .aggregate("N", over(Aggregate::Op::kCount, {pattern("kind", {var("C"), var("K")})}))
            .then("per_kind", {var("K"), var("N")}));
    engine.add_rule(RuleBuilder("sightings")
                        .when("kind", {var("C"), any()})
                        .aggregate("N", over(Aggregate::Op::kCount,
                                             {pattern("candidate", {any(), var("C"), any()})}))
                        .then("sightings", {var("C"), var("N")}));
    Reference reference;
    for (int step = 0; step < 300; ++step) {
      Batch batch;
      const int ops = 1 + static_cast<int>(rng() % 4);  // several changes in one step too
      for (int k = 0; k < ops; ++k) {
        const int det = static_cast<int>(rng() % 3);
        const int obj = static_cast<int>(rng() % 5);
        const std::string d = "d" + std::to_string(det);
        const std::string o = "o" + std::to_string(obj);
        switch (rng() % 4) {
          case 0: {
            // Distances with ties: few values.
            const int tenths = static_cast<int>(rng() % 4);
            auto old = reference.distance.find({det, obj});
            if (old != reference.distance.end()) {
              batch.retract_fact(engine.parse_atom(candidate(d, o, static_cast<int>(old->second))));
            }
            reference.distance[{det, obj}] = tenths;
            batch.assert_fact(engine.parse_atom(candidate(d, o, tenths)));
            break;
          }
          case 1: {
            auto old = reference.distance.find({det, obj});
            if (old == reference.distance.end()) break;
            batch.retract_fact(engine.parse_atom(candidate(d, o, static_cast<int>(old->second))));
            reference.distance.erase(old);
            break;
          }
          case 2: {
            const int kind = static_cast<int>(rng() % 3);
            reference.kind[obj] = kind;  // functional: replaces the old kind
            batch.assert_fact(engine.parse_atom("kind(" + o + ", " + std::to_string(kind) + ")"));
            break;
          }
          default: {
            auto old = reference.kind.find(obj);
            if (old == reference.kind.end()) break;
            batch.retract_fact(
                engine.parse_atom("kind(" + o + ", " + std::to_string(old->second) + ")"));
            reference.kind.erase(old);
            break;
          }
        }
      }
      engine.apply(batch);
      // The reference writes distances with std::to_string; the engine as doubles.
      std::set<std::string> expected;
      for (std::string s : reference.expected()) {
        for (const char* six : {".000000"}) {
          for (auto at = s.find(six); at != std::string::npos; at = s.find(six)) {
            s.replace(at, 7, ".0");
          }
        }
        expected.insert(s);
      }
      ASSERT_EQ(in_facts(engine), expected) << "seed " << seed << ", step " << step;
    }
  }
}

}  // namespace
}  // namespace scenekb::engine
