// Engine::what_if: hypothetical operations leave the engine exactly as it was, and preview
// what running them for real then changes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::changes;

Literal pattern(std::string predicate, std::vector<PatternArg> args) {
  return Literal::positive({std::move(predicate), std::move(args), {}});
}

// A rule set with every feature a what-if has to put back: recursion, negation, an
// aggregate, a functional premise, event updates with a clock and fresh identifiers, and an
// update triggered by a fact going IN.
void add_blocks_world(Engine& engine) {
  engine.declare_functional("color", 2, 1);
  engine.declare_functional("confidence", 2, 1);
  engine.add_rule(RuleBuilder("above_direct")
                      .when("on", {var("X"), var("Y")})
                      .then("above", {var("X"), var("Y")}));
  engine.add_rule(RuleBuilder("above_chain")
                      .when("on", {var("X"), var("Y")})
                      .when("above", {var("Y"), var("Z")})
                      .then("above", {var("X"), var("Z")}));
  engine.add_rule(RuleBuilder("covered").when("on", {any(), var("Y")}).then("covered", {var("Y")}));
  engine.add_rule(RuleBuilder("clear")
                      .when("block", {var("X")})
                      .unless("covered", {var("X")})
                      .then("clear", {var("X")}));
  Aggregate count;
  count.op = Aggregate::Op::kCount;
  count.body = {pattern("above", {any(), var("B")})};
  engine.add_rule(RuleBuilder("load")
                      .when("block", {var("B")})
                      .aggregate("N", count)
                      .then("load", {var("B"), var("N")}));
  engine.add_rule(RuleBuilder("red_clear")
                      .when("clear", {var("X")})
                      .when("color", {var("X"), sym("red")})
                      .then("red_top", {var("X")}));
  engine.add_update_rule(
      UpdateRuleBuilder("seen_raises")
          .on("seen", {var("O")})
          .when("confidence", {var("O"), var("C")})
          .assert_fact("confidence", {ev("O"), Expr::call("min", {100, ev("C") + 10})})
          .build());
  engine.add_update_rule(UpdateRuleBuilder("spawn_block")
                             .on("spawn", {var("Col")})
                             .fresh("N", "blk")
                             .assert_fact("block", {ev("N")})
                             .assert_fact("color", {ev("N"), ev("Col")})
                             .assert_fact("confidence", {ev("N"), 50})
                             .build());
  engine.add_update_rule(UpdateRuleBuilder("covered_noted")
                             .on_in("covered", {var("X")})
                             .assert_fact("was_covered", {ev("X")})
                             .build());
}

// Everything a caller can read of the engine, as text: facts with their premise flags and
// provenance, every justification of every IN fact, the explanation of each, the history of
// every symbol, the clock.
std::string to_text(const std::string& s) { return s; }
std::string to_text(const std::pair<const std::string, std::string>& p) {
  return p.first + " = " + p.second;
}

struct Snapshot {
  std::map<std::string, std::string> facts;  // fact -> "premise source@time" or "derived"
  std::multiset<std::string> justifications;
  std::map<std::string, std::string> explanations;
  std::map<std::string, std::string> history;
  std::string now;
};

// The first difference between two snapshots, as text; empty if they are equal.
template <class Container>
std::multiset<std::string> lines(const Container& c) {
  std::multiset<std::string> out;
  for (const auto& item : c) out.insert(to_text(item));
  return out;
}

template <class Container>
std::string first_difference(const char* what, const Container& now, const Container& before) {
  const std::multiset<std::string> a = lines(now);
  const std::multiset<std::string> b = lines(before);
  for (const std::string& item : a) {
    if (a.count(item) != b.count(item)) return std::string(what) + " now has " + item;
  }
  for (const std::string& item : b) {
    if (a.count(item) != b.count(item)) return std::string(what) + " had " + item;
  }
  return "";
}

std::string difference(const Snapshot& now, const Snapshot& before) {
  std::string d = first_difference("facts", now.facts, before.facts);
  if (d.empty()) d = first_difference("justifications", now.justifications, before.justifications);
  if (d.empty()) d = first_difference("explanations", now.explanations, before.explanations);
  if (d.empty()) d = first_difference("history", now.history, before.history);
  if (d.empty() && now.now != before.now) d = "clock " + now.now + " was " + before.now;
  return d;
}

Snapshot snapshot(const Engine& engine, const std::vector<std::string>& symbols) {
  Snapshot s;
  for (FactId f : engine.facts()) {
    const std::string text = engine.format(engine.atom(f));
    std::string how = "derived";
    if (engine.is_premise(f)) how = "premise";
    s.facts[text] = how;
    for (JustificationId j : engine.justifications(f)) {
      const JustificationInfo info = engine.justification(j);
      std::string line =
          text + " <- rule " + std::to_string(info.rule.value()) + (info.valid ? " valid" : "");
      for (FactId in : info.in) line += " +" + engine.format(engine.atom(in));
      for (FactId out : info.out) line += " -" + engine.format(engine.atom(out));
      for (const Binding& b : info.bindings) line += " " + b.first + "=" + b.second;
      s.justifications.insert(line);
    }
    s.explanations[text] = engine.explain(f).to_string();
  }
  for (const std::string& symbol : symbols) {
    std::string records;
    for (const UpdateRecord& r : engine.history(symbol)) records += r.to_string() + "\n";
    s.history[symbol] = records;
  }
  s.now = engine.now() ? std::to_string(*engine.now()) : "none";
  return s;
}

// One hypothetical (or real) operation.
struct Op {
  enum Kind { kAssertOn, kRetractOn, kColor, kSeen, kSpawn, kRetractBlock, kAssertBlock } kind;
  std::string a, b;
  double time = 0;
};

std::string describe(const Op& op) {
  static const char* const kNames[] = {"assert on", "retract on",    "color",       "seen",
                                       "spawn",     "retract block", "assert block"};
  return std::string(kNames[op.kind]) + "(" + op.a + "," + op.b + ")";
}

ChangeSet run(Engine& engine, const Op& op) {
  auto atom = [&](const std::string& text) { return engine.parse_atom(text); };
  switch (op.kind) {
    case Op::kAssertOn:
      return engine.assert_fact(atom("on(" + op.a + ", " + op.b + ")"), {"test", op.time});
    case Op::kRetractOn:
      return engine.retract_fact(atom("on(" + op.a + ", " + op.b + ")"));
    case Op::kColor:
      return engine.assert_fact(atom("color(" + op.a + ", " + op.b + ")"), {"camera"});
    case Op::kSeen:
      return engine.fire(atom("seen(" + op.a + ")"), {"linemod", op.time});
    case Op::kSpawn:
      return engine.fire(atom("spawn(" + op.b + ")"), {"segment", op.time});
    case Op::kRetractBlock:
      return engine.retract_fact(atom("block(" + op.a + ")"));
    case Op::kAssertBlock: {
      Batch batch;
      batch.assert_fact(atom("block(" + op.a + ")"), {"user"});
      batch.assert_fact(atom("confidence(" + op.a + ", 40)"), {"user"});
      return engine.apply(batch);
    }
  }
  return {};
}

class WhatIfProperty : public ::testing::TestWithParam<int> {};

TEST_P(WhatIfProperty, RandomHypotheticalBatchesLeaveTheEngineAsItWasAndPreviewTheCommit) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()));
  const std::vector<std::string> blocks = {"b1", "b2", "b3", "b4", "b5", "b6", "blk1", "blk2"};
  const std::vector<std::string> colors = {"red", "green", "blue"};
  auto pick = [&](const std::vector<std::string>& from) {
    return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
  };
  double time = 0;
  auto random_op = [&] {
    Op op{static_cast<Op::Kind>(std::uniform_int_distribution<int>(0, 6)(rng)), pick(blocks),
          pick(blocks)};
    if (op.kind == Op::kColor || op.kind == Op::kSpawn) op.b = pick(colors);
    time += std::uniform_int_distribution<int>(0, 2)(rng) * 0.5;  // sometimes the same time
    op.time = time;
    return op;
  };
  // Odd seeds sweep the store and remake plans at every chance, between the what-ifs.
  EngineOptions options;
  if (GetParam() % 2 == 1) {
    options.garbage_slack = 0;
    options.replan_min_facts = 0;
    options.range_scan_min_facts = 0;
  }
  Engine engine(options);
  add_blocks_world(engine);
  for (int i = 0; i < 25; ++i) run(engine, random_op());

  for (int step = 0; step < 40; ++step) {
    std::vector<Op> batch;
    const double time_before = time;
    for (int n = std::uniform_int_distribution<int>(1, 4)(rng); n > 0; --n)
      batch.push_back(random_op());
    std::string trace;
    for (const Op& op : batch) trace += describe(op) + " ";
    SCOPED_TRACE("seed " + std::to_string(GetParam()) + " step " + std::to_string(step) + ": " +
                 trace);

    std::vector<std::string> symbols = blocks;
    for (const std::string& c : colors) symbols.push_back(c);
    const Snapshot before = snapshot(engine, symbols);
    const ChangeSet preview = engine.what_if([&](Engine& e) {
      for (const Op& op : batch) run(e, op);
    });
    ASSERT_EQ(difference(snapshot(engine, symbols), before), "");

    if (std::uniform_int_distribution<int>(0, 1)(rng) == 0) {
      time = time_before;  // not committed: the times can be used again
      continue;
    }
    ChangeSet real;
    for (const Op& op : batch) real = ChangeSet::compose(real, run(engine, op));
    EXPECT_EQ(changes(engine, preview), changes(engine, real));
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, WhatIfProperty, ::testing::Range(1, 41));

class WhatIfTest : public ::testing::Test {
 protected:
  void SetUp() override { add_blocks_world(engine); }
  Atom a(const char* text) { return engine.parse_atom(text); }
  Engine engine;
};

TEST_F(WhatIfTest, RetractingTheBaseOfATowerPreviewsTheCascadeAndChangesNothing) {
  for (const char* b : {"block(b1)", "block(b2)", "block(b3)", "on(b2, b1)", "on(b3, b2)"}) {
    engine.assert_fact(a(b));
  }
  const ChangeSet preview = engine.what_if([&](Engine& e) { e.retract_fact(a("on(b2, b1)")); });
  const std::set<std::string> shown = changes(engine, preview);
  EXPECT_TRUE(shown.contains("-on(b2, b1)"));
  EXPECT_TRUE(shown.contains("-above(b3, b1)"));
  EXPECT_TRUE(shown.contains("+clear(b1)"));
  EXPECT_TRUE(engine.holds(a("above(b3, b1)")));
  EXPECT_FALSE(engine.holds(a("clear(b1)")));
}

TEST_F(WhatIfTest, TheBodyReadsTheHypotheticalState) {
  engine.assert_fact(a("block(b1)"));
  bool clear_inside = true;
  engine.what_if([&](Engine& e) {
    e.assert_fact(a("on(b2, b1)"));
    clear_inside = e.holds(a("clear(b1)"));
  });
  EXPECT_FALSE(clear_inside);
  EXPECT_TRUE(engine.holds(a("clear(b1)")));
}

TEST_F(WhatIfTest, AFreshIdentifierPreviewedIsTheOneTheCommitGives) {
  const ChangeSet preview = engine.what_if([&](Engine& e) { e.fire(a("spawn(red)")); });
  EXPECT_TRUE(changes(engine, preview).contains("+block(blk1)"));
  // find_atom, not parse_atom: interning the name would claim it (the next test).
  EXPECT_FALSE(engine.holds(*engine.find_atom("block(blk1)")));
  const ChangeSet real = engine.fire(a("spawn(red)"));
  EXPECT_EQ(changes(engine, real), changes(engine, preview));
}

TEST_F(WhatIfTest, AProvisionalNameTheCallerUsesIsNotMintedAgain) {
  engine.what_if([&](Engine& e) { e.fire(a("spawn(red)")); });  // blk1, provisional
  engine.assert_fact(a("block(blk1)"));                         // the caller names it: claimed
  const ChangeSet real = engine.fire(a("spawn(green)"));
  EXPECT_TRUE(changes(engine, real).contains("+block(blk2)"));
}

TEST_F(WhatIfTest, TheClockGoesBackAfterAPreview) {
  engine.fire(a("seen(b1)"), {"camera", 1.0});
  engine.what_if([&](Engine& e) { e.fire(a("seen(b1)"), {"camera", 5.0}); });
  EXPECT_EQ(engine.now(), 1.0);
  EXPECT_NO_THROW(engine.fire(a("seen(b1)"), {"camera", 2.0}));
}

TEST_F(WhatIfTest, ABodyThatThrowsLeavesTheEngineAsItWasAndTheErrorGoesOn) {
  engine.fire(a("seen(b1)"), {"camera", 3.0});
  engine.assert_fact(a("block(b1)"));
  const Snapshot before = snapshot(engine, {"b1"});
  EXPECT_THROW(engine.what_if([&](Engine& e) {
    e.assert_fact(a("on(b2, b1)"));
    e.fire(a("seen(b1)"), {"camera", 1.0});  // time goes backwards
  }),
               EngineError);
  EXPECT_EQ(difference(snapshot(engine, {"b1"}), before), "");
}

TEST_F(WhatIfTest, RulesDoNotChangeInsideAWhatIfNorDoesOneNest) {
  EXPECT_THROW(engine.what_if([&](Engine& e) {
    e.add_rule(RuleBuilder("r").when("block", {var("X")}).then("thing", {var("X")}));
  }),
               EngineError);
  EXPECT_THROW(engine.what_if([&](Engine& e) { e.what_if([](Engine&) {}); }), EngineError);
  EXPECT_FALSE(engine.find_rule("r").has_value());
  EXPECT_NO_THROW(engine.assert_fact(a("block(b1)")));
}

// Undoing returns to a state within the limits but may pass them on the way (gains come
// before losses); found by a hostile test at max_facts just above the KB's size.
TEST(WhatIfLimits, AWhatIfAtTheLimitsIsUndoneAndTheEngineStaysUsable) {
  for (std::size_t limit = 8; limit < 40; ++limit) {
    EngineOptions options;
    options.max_facts = limit;
    options.max_justifications = limit;
    Engine engine(options);
    add_blocks_world(engine);
    for (const char* f : {"block(b1)", "block(b2)", "block(b3)", "on(b2, b1)"}) {
      try {
        engine.assert_fact(engine.parse_atom(f));
      } catch (const ResourceLimitError&) {
        break;
      }
    }
    const std::set<std::string> before = testing::in_facts(engine);
    int limited = 0;  // the body passed a limit: that operation was undone, then the what-if
    try {
      engine.what_if([&](Engine& e) {
        e.retract_fact(e.parse_atom("on(b2, b1)"));
        e.assert_fact(e.parse_atom("on(b3, b2)"));
        e.assert_fact(e.parse_atom("on(b1, b3)"));
      });
    } catch (const ResourceLimitError&) {
      ++limited;
    }
    RecordProperty("limited_at_" + std::to_string(limit), limited);
    ASSERT_EQ(testing::in_facts(engine), before) << "max_facts " << limit;
    // Usable: a failed undo would make every call throw.
    ASSERT_NO_THROW(engine.retract_fact(engine.parse_atom("block(b1)"))) << "max_facts " << limit;
  }
}

TEST_F(WhatIfTest, APreviewWritesNoHistory) {
  engine.assert_fact(a("confidence(b1, 10)"));
  engine.fire(a("seen(b1)"));
  ASSERT_EQ(engine.history("b1").size(), 1U);
  engine.what_if([&](Engine& e) { e.fire(a("seen(b1)")); });
  EXPECT_EQ(engine.history("b1").size(), 1U);
}

}  // namespace
}  // namespace scenekb::engine
