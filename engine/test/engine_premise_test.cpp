// Premises: asserting, retracting, batches and their change sets.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;
using testing::in_facts;

class PremiseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    engine.add_rule(
        RuleBuilder("covered").when("on", {any(), var("X")}).then("covered", {var("X")}));
  }
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(PremiseTest, AssertingAPremiseReportsItAndWhatItDerives) {
  ChangeSet cs = engine.assert_fact(a("on(b2, b1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"+on(b2, b1)", "+covered(b1)"}));
  EXPECT_TRUE(engine.holds(a("covered(b1)")));
  EXPECT_TRUE(engine.is_premise(*engine.find(a("on(b2, b1)"))));
  EXPECT_FALSE(engine.is_premise(*engine.find(a("covered(b1)"))));
}

TEST_F(PremiseTest, AssertingTheSamePremiseTwiceChangesNothingTheSecondTime) {
  engine.assert_fact(a("on(b2, b1)"));
  EXPECT_TRUE(engine.assert_fact(a("on(b2, b1)")).empty());
}

TEST_F(PremiseTest, RetractingAnUnknownFactIsANoOp) {
  EXPECT_TRUE(engine.retract_fact(a("on(b9, b8)")).empty());
}

TEST_F(PremiseTest, ADerivedFactWithOtherSupportStaysIn) {
  engine.assert_fact(a("on(b2, b1)"));
  engine.assert_fact(a("on(b3, b1)"));
  ChangeSet cs = engine.retract_fact(a("on(b2, b1)"));
  EXPECT_EQ(changes(engine, cs), (std::set<std::string>{"-on(b2, b1)"}));
  EXPECT_TRUE(engine.holds(a("covered(b1)")));
}

TEST_F(PremiseTest, AssertingAFactOfADerivedPredicateIsRefusedAndChangesNothing) {
  engine.assert_fact(a("on(b2, b1)"));
  const auto before = in_facts(engine);
  Batch b;
  b.assert_fact(a("on(b3, b2)")).assert_fact(a("covered(b9)"));
  EXPECT_THROW(engine.apply(b), EngineError);
  EXPECT_EQ(in_facts(engine), before);
}

TEST_F(PremiseTest, ARuleThatWouldDeriveAPredicateWithPremisesIsRefused) {
  engine.assert_fact(a("block(b1)"));
  EXPECT_THROW(
      engine.add_rule(
          RuleBuilder("blocks_from_on").when("on", {var("X"), any()}).then("block", {var("X")})),
      RuleError);
  EXPECT_FALSE(engine.find_rule("blocks_from_on"));
}

TEST_F(PremiseTest, ABatchThatAssertsAndRetractsTheSameFactReportsNoChange) {
  Batch b;
  b.assert_fact(a("on(b2, b1)")).retract_fact(a("on(b2, b1)"));
  EXPECT_TRUE(engine.apply(b).empty());
  EXPECT_TRUE(in_facts(engine).empty());
}

TEST_F(PremiseTest, ABatchIsOnePropagationWithOneChangeSet) {
  Batch b;
  b.assert_fact(a("on(b2, b1)")).assert_fact(a("on(b3, b2)"));
  ChangeSet cs = engine.apply(b);
  EXPECT_EQ(changes(engine, cs),
            (std::set<std::string>{"+on(b2, b1)", "+on(b3, b2)", "+covered(b1)", "+covered(b2)"}));
}

TEST_F(PremiseTest, WrongArityIsATypedError) {
  Atom bad{engine.predicate("on", 2), {engine.symbol("b1")}};
  EXPECT_THROW(engine.assert_fact(bad), ArityError);
  EXPECT_THROW(engine.parse_atom("on(b1)"), ArityError);
}

TEST_F(PremiseTest, ChangeSetsKeepTheirAtomsAfterTheFactsAreCollected) {
  EngineOptions options;
  options.garbage_slack = 0;  // sweep at every operation
  Engine small(options);
  ChangeSet first = small.assert_fact(small.parse_atom("p(1)"));
  small.retract_fact(small.parse_atom("p(1)"));
  small.assert_fact(small.parse_atom("q(2)"));  // may reuse p(1)'s slot
  EXPECT_EQ(small.format(first[0].atom), "p(1)");
}

TEST_F(PremiseTest, QueryReturnsEveryBindingOfAConjunction) {
  engine.assert_fact(a("on(b2, b1)"));
  engine.assert_fact(a("on(b3, b2)"));
  std::vector<Solution> s = engine.query({Literal::positive({"on", {var("X"), var("Y")}, {}}),
                                          Literal::positive({"covered", {var("X")}, {}})});
  ASSERT_EQ(s.size(), 1U);
  EXPECT_EQ(engine.symbols().name(s[0].at("X").as_symbol()), "b2");
  EXPECT_EQ(engine.symbols().name(s[0].at("Y").as_symbol()), "b1");
}

TEST_F(PremiseTest, ProvenanceOfAPremiseIsShownByExplain) {
  engine.assert_fact(a("on(b2, b1)"), {"linemod", 12.5});
  Explanation ex = engine.explain(*engine.find(a("on(b2, b1)")));
  EXPECT_EQ(ex.root.kind, ExplanationNode::Kind::kPremise);
  EXPECT_EQ(ex.root.source, "linemod");
  EXPECT_EQ(ex.root.time, 12.5);
  EXPECT_THAT(ex.to_string(), ::testing::HasSubstr("premise from linemod at t=12.5"));
}

}  // namespace
}  // namespace scenekb::engine
