// Event-triggered update rules: persistent (o-support) changes to premises.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;

class UpdateRuleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    engine.declare_functional("confidence", 2, 1);
    // confidence(?o) += 10 on each recognition, clamped to 100.
    engine.add_update_rule(
        UpdateRuleBuilder("seen_raises_confidence")
            .on("seen", {var("O")})
            .when("confidence", {var("O"), var("C")})
            .assert_fact("confidence", {ev("O"), Expr::call("min", {100, ev("C") + 10})})
            .build());
    // A tick lowers the confidence of everything expected but unseen; at 0 the object goes.
    engine.add_update_rule(UpdateRuleBuilder("unseen_lowers_confidence")
                               .on("tick", {any()})
                               .when("confidence", {var("O"), var("C")})
                               .when("expected", {var("O")})
                               .let("N", Expr::call("max", {0, ev("C") - 40}))
                               .test(ev("N") > 0)
                               .assert_fact("confidence", {ev("O"), ev("N")})
                               .build());
    engine.add_update_rule(UpdateRuleBuilder("forget_at_zero")
                               .on("tick", {any()})
                               .when("confidence", {var("O"), var("C")})
                               .when("expected", {var("O")})
                               .test(ev("C") - 40 <= 0)
                               .retract_fact("confidence", {ev("O"), std::nullopt})
                               .retract_fact("in_scene", {ev("O")})
                               .build());
    engine.add_rule(RuleBuilder("visible_if_in_scene")
                        .when("in_scene", {var("O")})
                        .then("expected", {var("O")}));
  }
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(UpdateRuleTest, AnEventChangesANumericValueThatPersists) {
  engine.assert_fact(a("confidence(b1, 50)"));
  ChangeSet cs = engine.fire(a("seen(b1)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-confidence(b1, 50)", "+confidence(b1, 60)"}));
  EXPECT_TRUE(engine.holds(a("confidence(b1, 60)")));
  EXPECT_TRUE(engine.is_premise(*engine.find(a("confidence(b1, 60)"))));
}

TEST_F(UpdateRuleTest, UpdatesClampThroughTheirExpressions) {
  engine.assert_fact(a("confidence(b1, 95)"));
  engine.fire(a("seen(b1)"));
  EXPECT_TRUE(engine.holds(a("confidence(b1, 100)")));
  EXPECT_TRUE(engine.fire(a("seen(b1)")).empty());
}

TEST_F(UpdateRuleTest, AnEventForAnUnknownObjectChangesNothing) {
  EXPECT_TRUE(engine.fire(a("seen(b9)")).empty());
}

TEST_F(UpdateRuleTest, ReachingZeroRetractsPremisesAndTheirDerivationsCascade) {
  engine.assert_fact(a("confidence(b1, 70)"));
  engine.assert_fact(a("in_scene(b1)"));
  EXPECT_TRUE(engine.holds(a("expected(b1)")));
  engine.fire(a("tick(1)"));
  EXPECT_TRUE(engine.holds(a("confidence(b1, 30)")));
  ChangeSet cs = engine.fire(a("tick(2)"));
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"-confidence(b1, 30)", "-in_scene(b1)", "-expected(b1)"}));
}

TEST_F(UpdateRuleTest, AllRulesSeeTheStateBeforeTheEvent) {
  // Both tick rules read confidence 40: one would lower it to 0 (but its test rejects that),
  // the other forgets the object. Neither sees the other's effect.
  engine.assert_fact(a("confidence(b1, 40)"));
  engine.assert_fact(a("in_scene(b1)"));
  engine.fire(a("tick(1)"));
  EXPECT_TRUE(testing::in_facts(engine).empty());
}

TEST_F(UpdateRuleTest, RulesDeriveFromAnEventWhileItIsFiredAndItsUpdatesSeeWhatTheyDerived) {
  // `claims(?o)` holds only during a `seen` event for ?o; the update reads it.
  engine.add_rule(RuleBuilder("claim").when("seen", {var("O")}).then("claims", {var("O")}));
  engine.add_update_rule(UpdateRuleBuilder("claimed_is_known")
                             .on("seen", {var("O")})
                             .when("claims", {var("O")})
                             .assert_fact("known", {ev("O")})
                             .build());
  const ChangeSet cs = engine.fire(a("seen(b1)"));
  // Neither the event nor what followed from it holds afterwards, and the change set shows
  // only what differs from before the event.
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"+known(b1)"}));
  EXPECT_FALSE(engine.holds(a("seen(b1)")));
  EXPECT_FALSE(engine.holds(a("claims(b1)")));
}

TEST_F(UpdateRuleTest, OnlyTheFirstAlternativeWithAMatchFires) {
  UpdateRule u = UpdateRuleBuilder("classify")
                     .on("probe", {var("O")})
                     .when("red", {var("O")})
                     .assert_fact("kind", {ev("O"), Expr(Constant::symbol("hot"))})
                     .build();
  UpdateRule blue = UpdateRuleBuilder("")
                        .when("blue", {var("O")})
                        .assert_fact("kind", {ev("O"), Expr(Constant::symbol("cold"))})
                        .build();
  UpdateRule other = UpdateRuleBuilder("")
                         .assert_fact("kind", {ev("O"), Expr(Constant::symbol("unknown"))})
                         .build();
  u.otherwise.push_back({blue.conditions, blue.actions, {}, {}});
  u.otherwise.push_back({other.conditions, other.actions, {}, {}});
  engine.add_update_rule(u);
  engine.assert_fact(a("red(r)"));
  engine.assert_fact(a("blue(r)"));  // red wins: the first branch matched
  engine.assert_fact(a("blue(b)"));
  engine.fire(a("probe(r)"));
  engine.fire(a("probe(b)"));
  engine.fire(a("probe(x)"));
  EXPECT_TRUE(engine.holds(a("kind(r, hot)")));
  EXPECT_FALSE(engine.holds(a("kind(r, cold)")));
  EXPECT_TRUE(engine.holds(a("kind(b, cold)")));
  EXPECT_FALSE(engine.holds(a("kind(b, unknown)")));
  EXPECT_TRUE(engine.holds(a("kind(x, unknown)")));
}

TEST_F(UpdateRuleTest, FreshIdentifiersAreUniqueEvenForTwoMatchesOfOneEvent) {
  const UpdateRule u = UpdateRuleBuilder("new_objects")
                           .on("frame", {any()})
                           .when("detection", {var("D")})
                           .fresh("O", "obj")
                           .assert_fact("object", {ev("O")})
                           .assert_fact("made_from", {ev("O"), ev("D")})
                           .build();
  auto run = [&](Engine& e) {
    e.add_update_rule(u);
    e.assert_fact(e.parse_atom("object(obj1)"));  // taken already: never made again
    e.assert_fact(e.parse_atom("detection(d1)"));
    e.assert_fact(e.parse_atom("detection(d2)"));
    e.fire(e.parse_atom("frame(1)"));
    return testing::in_facts(e);
  };
  const std::set<std::string> facts = run(engine);
  EXPECT_EQ(facts.count("object(obj1)") + facts.count("object(obj2)") + facts.count("object(obj3)"),
            3U);
  const bool d1_first = facts.count("made_from(obj2, d1)") > 0;
  EXPECT_EQ(facts.count(d1_first ? "made_from(obj3, d2)" : "made_from(obj3, d1)"), 1U);
  Engine again;  // the same history gives the same identifiers
  EXPECT_EQ(run(again), facts);
  engine.fire(a("frame(2)"));
  EXPECT_EQ(testing::in_facts(engine).count("object(obj5)"), 1U);
}

TEST_F(UpdateRuleTest, AFreshIdentifierNeedsAVariableOfItsOwn) {
  EXPECT_THROW(engine.add_update_rule(UpdateRuleBuilder("bad")
                                          .on("frame", {var("O")})
                                          .fresh("O", "obj")
                                          .assert_fact("object", {ev("O")})
                                          .build()),
               RuleError);
  EXPECT_THROW(engine.add_update_rule(UpdateRuleBuilder("bad")
                                          .on("frame", {any()})
                                          .fresh("O", "9lives")
                                          .assert_fact("object", {ev("O")})
                                          .build()),
               RuleError);
}

TEST_F(UpdateRuleTest, AnEventWithATimeSetsTheClockBeforeItsUpdatesAreMatched) {
  engine.add_update_rule(UpdateRuleBuilder("stamp")
                             .on("seen", {var("O")})
                             .when("now", {var("T")})
                             .assert_fact("stamped", {ev("O"), ev("T")})
                             .build());
  EXPECT_FALSE(engine.now());
  const ChangeSet cs = engine.fire(a("seen(b1)"), {"linemod", 1.5});
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"+now(1.5)", "+stamped(b1, 1.5)"}));
  EXPECT_EQ(engine.now(), 1.5);
  engine.fire(a("seen(b2)"), {"linemod", 2.0});
  EXPECT_TRUE(engine.holds(a("now(2.0)")));
  EXPECT_FALSE(engine.holds(a("now(1.5)")));  // one time at a time
  // Backwards: refused, nothing changes.
  const std::set<std::string> before = testing::in_facts(engine);
  EXPECT_THROW(engine.fire(a("seen(b3)"), {"linemod", 1.0}), EngineError);
  EXPECT_EQ(testing::in_facts(engine), before);
  EXPECT_EQ(engine.now(), 2.0);
  // No time: the clock stays.
  engine.fire(a("seen(b4)"));
  EXPECT_TRUE(engine.holds(a("stamped(b4, 2.0)")));
}

TEST_F(UpdateRuleTest, AnEventThatIsAlsoAStandingFactStaysOneAfterTheEvent) {
  engine.assert_fact(a("seen(b1)"));
  engine.fire(a("seen(b1)"));
  EXPECT_TRUE(engine.holds(a("seen(b1)")));
}

TEST_F(UpdateRuleTest, AnUpdatedPremiseRemembersWhichRuleMadeIt) {
  engine.assert_fact(a("confidence(b1, 50)"));
  engine.fire(a("seen(b1)"), {"linemod", 3.0});
  Explanation ex = engine.explain(*engine.find(a("confidence(b1, 60)")));
  EXPECT_EQ(ex.root.source, "update seen_raises_confidence on seen(b1) from linemod at t=3.0");
  EXPECT_EQ(ex.root.time, 3.0);
  // What the update saw when it fired, long after the event has gone.
  ASSERT_TRUE(ex.root.update.has_value());
  const UpdateRecord& r = *ex.root.update;
  EXPECT_EQ(r.update, "seen_raises_confidence");
  EXPECT_EQ(r.alternative, 0U);
  EXPECT_EQ(r.event, "seen(b1)");
  EXPECT_EQ(r.event_source, "linemod");
  EXPECT_EQ(r.bindings, (std::vector<Binding>{{"?O", "b1"}, {"?C", "50"}}));
  EXPECT_EQ(r.conditions, std::vector<std::string>{"confidence(b1, 50)"});
  EXPECT_EQ(r.actions, std::vector<std::string>{"+confidence(b1, 60)"});
}

// An engine whose update `seen(O, N)` writes count(O) = N, a functional fact: every fire
// writes O's history.
Engine counting(const EngineOptions& options) {
  Engine e(options);
  e.add_update_rule(UpdateRuleBuilder("seen")
                        .on("seen", {var("O"), var("N")})
                        .assert_fact("count", {ev("O"), ev("N")})
                        .build());
  e.declare_functional("count", 2, 1);
  return e;
}

// At most history_symbols symbols keep a history: a new one takes the ring of the symbol
// written longest ago, however long ago it was made.
TEST_F(UpdateRuleTest, OnlyTheSymbolsWrittenLatestKeepAHistory) {
  EngineOptions options;
  options.history_symbols = 2;
  Engine small = counting(options);
  const auto seen = [&](const char* o, int n) {
    small.fire(small.parse_atom(std::string("seen(") + o + ", " + std::to_string(n) + ")"));
  };
  seen("b1", 1);
  seen("b2", 1);
  seen("b1", 2);  // b1 written last: b2 is the one written longest ago
  seen("b3", 1);
  EXPECT_EQ(small.history("b1").size(), 2U);
  EXPECT_TRUE(small.history("b2").empty());
  EXPECT_EQ(small.history("b3").size(), 1U);
  EXPECT_EQ(small.holdings().history_symbols, 2U);
  EXPECT_EQ(small.holdings().history_records, 3U);
  // One fire that writes more new symbols than the bound keeps them all until the next.
  small.add_update_rule(UpdateRuleBuilder("pair")
                            .on("pair", {var("A"), var("B"), var("C")})
                            .assert_fact("count", {ev("A"), 1})
                            .assert_fact("count", {ev("B"), 1})
                            .assert_fact("count", {ev("C"), 1})
                            .build());
  small.fire(small.parse_atom("pair(c1, c2, c3)"));
  EXPECT_EQ(small.history("c1").size(), 1U);
  EXPECT_EQ(small.history("c3").size(), 1U);
  seen("b1", 3);
  EXPECT_EQ(small.holdings().history_symbols, 2U);  // back to the bound, b1 and c3
}

TEST_F(UpdateRuleTest, TheHistoryOfASymbolListsWhatUpdatesDidToItOldestFirstAndBounded) {
  EngineOptions options;
  options.history_length = 3;
  Engine small = counting(options);
  for (int i = 1; i <= 5; ++i) {
    small.fire(small.parse_atom("seen(b1, " + std::to_string(i) + ")"),
               {"cam", static_cast<double>(i)});
  }
  small.fire(small.parse_atom("seen(b2, 9)"));
  const std::vector<UpdateRecord> h = small.history("b1");
  ASSERT_EQ(h.size(), 3U);  // the latest three of five
  EXPECT_EQ(h[0].actions, std::vector<std::string>{"+count(b1, 3)"});
  EXPECT_EQ(h[2].actions, std::vector<std::string>{"+count(b1, 5)"});
  EXPECT_EQ(h[2].time, 5.0);
  EXPECT_EQ(small.history("b2").size(), 1U);
  EXPECT_TRUE(small.history("b3").empty());  // unknown: nothing, and not interned
  EXPECT_FALSE(small.symbols().find("b3").valid());
}

TEST_F(UpdateRuleTest, EveryMatchOfOneOperationIsInTheHistoryAndForgettingNothingIsNot) {
  Engine e;
  e.add_update_rule(
      UpdateRuleBuilder("tally")
          .on("tally", {})
          .when("item", {var("X")})
          .assert_fact("counted", {Expr::constant(Constant::symbol("owner")), ev("X")})
          .retract_fact("absent", {ev("X")})
          .build());
  e.predicate("absent", 1);
  for (int i = 0; i < 7; ++i) e.assert_fact(e.parse_atom("item(i" + std::to_string(i) + ")"));
  e.fire(e.parse_atom("tally"));
  EXPECT_EQ(e.history("owner").size(), 7U);  // seven matches, one operation
  // `forget absent(i0)` had nothing to forget: the record says only what it made.
  const std::vector<UpdateRecord> h = e.history("owner");
  EXPECT_EQ(h[0].actions, std::vector<std::string>{"+counted(owner, i0)"});
}

TEST(UpdateRecords, AVariableOnlyANegationNamesHasNoValueInTheRecord) {
  Engine e;
  e.add_update_rule(UpdateRuleBuilder("free_hand")
                        .on("check", {var("O")})
                        .unless("held", {var("O"), var("Who"), Constant::symbol("left")})
                        .assert_fact("free", {ev("O")})
                        .build());
  e.assert_fact(e.parse_atom("held(b1, alice, right)"));  // a near miss for the negation
  e.fire(e.parse_atom("check(b1)"));
  const std::vector<UpdateRecord> h = e.history("b1");
  ASSERT_EQ(h.size(), 1U);
  EXPECT_EQ(h[0].bindings, (std::vector<Binding>{{"?O", "b1"}}));
  EXPECT_EQ(h[0].conditions, std::vector<std::string>{"not held(b1, ?Who, left)"});
}

TEST(EngineOptionsCheck, AHistoryLengthBeyondTheLimitIsRefused) {
  EngineOptions options;
  options.history_length = EngineOptions::kMaxHistoryLength + 1;
  EXPECT_THROW(Engine{options}, EngineError);
}

TEST_F(UpdateRuleTest, AFailedFireRecordsNoHistory) {
  EngineOptions options;
  options.max_facts = 3;
  Engine small(options);
  small.add_update_rule(UpdateRuleBuilder("grow")
                            .on("grow", {var("O")})
                            .assert_fact("a", {ev("O")})
                            .assert_fact("b", {ev("O")})
                            .assert_fact("c", {ev("O")})
                            .build());
  EXPECT_THROW(small.fire(small.parse_atom("grow(x)")), ResourceLimitError);
  EXPECT_TRUE(small.history("x").empty());
}

TEST_F(UpdateRuleTest, AnAssertWithAWildcardIsRejected) {
  UpdateRule bad = UpdateRuleBuilder("bad").on("e", {var("X")}).build();
  Action action;
  action.predicate = "p";
  action.args = {std::nullopt};
  bad.actions.push_back(action);
  EXPECT_THROW(engine.add_update_rule(bad), RuleError);
}

// Updates triggered by a fact going IN or OUT.
class ChangeTriggeredUpdates : public ::testing::Test {
 protected:
  void SetUp() override {
    // covered(X) while something is on X; when X stops being covered, it is `uncovered_at`
    // the current time; when it becomes covered, it is counted.
    engine.add_rule(
        RuleBuilder("covered").when("on", {any(), var("X")}).then("covered", {var("X")}));
    engine.declare_functional("uncovered_at", 2, 1);
    engine.declare_functional("times_covered", 2, 1);
    engine.add_update_rule(UpdateRuleBuilder("stamp")
                               .on_out("covered", {var("X")})
                               .when("clock", {var("T")})
                               .assert_fact("uncovered_at", {ev("X"), ev("T")})
                               .build());
    engine.add_update_rule(UpdateRuleBuilder("count")
                               .on_in("covered", {var("X")})
                               .when("times_covered", {var("X"), var("N")})
                               .assert_fact("times_covered", {ev("X"), ev("N") + 1})
                               .build());
    engine.assert_fact(a("clock(7)"));
    engine.assert_fact(a("times_covered(b1, 0)"));
  }
  Atom a(const std::string& text) { return engine.parse_atom(text); }
  std::vector<std::string> texts(const ChangeSet& cs) {
    std::vector<std::string> out;
    for (Change c : cs) out.push_back((c.in ? "+" : "-") + engine.format(c.atom));
    return out;
  }
  Engine engine;
};

TEST_F(ChangeTriggeredUpdates, AFactGoingInTriggersItsUpdateInTheSameOperation) {
  const ChangeSet cs = engine.assert_fact(a("on(b2, b1)"));
  EXPECT_THAT(texts(cs),
              ::testing::UnorderedElementsAre("+on(b2, b1)", "+covered(b1)",
                                              "-times_covered(b1, 0)", "+times_covered(b1, 1)"));
  // Explained like any update's premise: the change that triggered it.
  const Explanation ex = engine.explain(*engine.find(a("times_covered(b1, 1)")));
  ASSERT_TRUE(ex.root.update.has_value());
  EXPECT_EQ(ex.root.update->event, "+covered(b1)");
}

TEST_F(ChangeTriggeredUpdates, AFactGoingOutTriggersItsUpdateAgainstTheStateAfter) {
  engine.assert_fact(a("on(b2, b1)"));
  const ChangeSet cs = engine.retract_fact(a("on(b2, b1)"));
  EXPECT_THAT(texts(cs), ::testing::UnorderedElementsAre("-on(b2, b1)", "-covered(b1)",
                                                         "+uncovered_at(b1, 7)"));
}

TEST_F(ChangeTriggeredUpdates, AnEventsChangesTriggerThemToo) {
  engine.add_update_rule(UpdateRuleBuilder("put")
                             .on("put", {var("A"), var("B")})
                             .assert_fact("on", {ev("A"), ev("B")})
                             .build());
  engine.fire(a("put(b3, b1)"), {"arm", 8.0});
  EXPECT_TRUE(engine.holds(a("times_covered(b1, 1)")));
}

TEST_F(ChangeTriggeredUpdates, WhatTheyChangeTriggersNothingSoTheyCannotLoop) {
  // Each new count triggers the count again, but only once per operation.
  engine.add_update_rule(UpdateRuleBuilder("recount")
                             .on_in("times_covered", {var("X"), var("N")})
                             .assert_fact("times_covered", {ev("X"), ev("N") + 1})
                             .build());
  engine.assert_fact(a("times_covered(b1, 5)"));  // from outside: one round
  EXPECT_TRUE(engine.holds(a("times_covered(b1, 6)")));
  engine.assert_fact(a("on(b2, b1)"));  // `count` makes 7; that change triggers nothing
  EXPECT_TRUE(engine.holds(a("times_covered(b1, 7)")));
}

TEST_F(ChangeTriggeredUpdates, AFailureInTheTriggeredStepUndoesTheWholeOperation) {
  EngineOptions options;
  options.max_facts = 3;  // p(a) fits; p(a) with q, r and s does not
  Engine small(options);
  small.add_update_rule(UpdateRuleBuilder("grow")
                            .on_in("p", {var("X")})
                            .assert_fact("q", {ev("X")})
                            .assert_fact("r", {ev("X")})
                            .assert_fact("s", {ev("X")})
                            .build());
  EXPECT_THROW(small.assert_fact(small.parse_atom("p(a)")), ResourceLimitError);
  EXPECT_FALSE(small.holds(small.parse_atom("p(a)")));
  EXPECT_EQ(small.fact_count(), 0U);
  EXPECT_TRUE(small.history("a").empty());
}

}  // namespace
}  // namespace scenekb::engine

namespace scenekb::engine {
namespace {

// What made a change-triggered update fire stays explained after the trigger fact is gone:
// confirmed(c1) held because count(c1, 3); the update then retracted the count.
TEST(ChangeTriggeredUpdateRecords, KeepWhyTheirTriggerHeldAfterItStopsHolding) {
  Engine engine;
  engine.declare_functional("count", 2, 1);
  engine.add_rule(RuleBuilder("confirmed")
                      .when("count", {var("C"), var("N")})
                      .test(ev("N") >= 3)
                      .then("confirmed", {var("C")}));
  engine.add_update_rule(UpdateRuleBuilder("promote")
                             .on_in("confirmed", {var("C")})
                             .assert_fact("made", {ev("C")})
                             .retract_fact("count", {ev("C"), std::nullopt})
                             .build());
  engine.assert_fact(engine.parse_atom("count(c1, 3)"));
  EXPECT_FALSE(engine.holds(engine.parse_atom("confirmed(c1)")));  // the count is gone
  const std::optional<FactId> made = engine.find(engine.parse_atom("made(c1)"));
  ASSERT_TRUE(made.has_value());
  const Explanation why = engine.explain(*made);
  ASSERT_TRUE(why.root.update.has_value());
  EXPECT_EQ(why.root.update->trigger_held,
            "confirmed(c1) held by rule confirmed from count(c1, 3)");
  EXPECT_NE(why.to_string().find("  when confirmed(c1) held by rule confirmed from count(c1, 3)"),
            std::string::npos)
      << why.to_string();
  // The history keeps it too.
  const std::vector<UpdateRecord> history = engine.history("c1");
  ASSERT_FALSE(history.empty());
  EXPECT_EQ(history.front().trigger_held, why.root.update->trigger_held);
}

}  // namespace
}  // namespace scenekb::engine
