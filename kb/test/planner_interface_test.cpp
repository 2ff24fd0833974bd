// What a task planner embeds: actions told to the model with their provenance, confirmed or
// refuted by later observations; watched preconditions; previews of hypothetical batches.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "scenekb/kb/world_model.h"
#include "tabletop_test_support.h"

namespace scenekb::kb {
namespace {

class PlannerInterface : public ::testing::Test {
 protected:
  WorldModel model{SCENEKB_TABLETOP_RULES};
  double t = 0;

  void SetUp() override { model.observe(Observation{t, test::camera_at_the_table()}); }
  engine::ChangeSet see(const char* color, double x, double y, double z = 0.025) {
    return model.observe(Observation{t, test::small_cube(color, x, y, z)});
  }
  engine::ChangeSet tick(double dt = 0.1) {
    t += dt;
    return model.observe(Observation{t, Tick{}});
  }
  // Three blocks on the table: obj1 red at x=-0.1, obj2 green at 0, obj3 blue at 0.1.
  void three_blocks() {
    see("red", -0.1, 0);
    see("green", 0, 0);
    see("blue", 0.1, 0);
    tick();
  }
  engine::ChangeSet act(const Action& a) { return model.act(a); }
  engine::ChangeSet pick(const char* o) { return act({t += 0.1, Pick{o}}); }
  engine::ChangeSet place_on(const char* o, const char* b) {
    return act({t += 0.1, PlaceOn{o, b}});
  }
  bool kb_has(const std::string& fact) {
    const engine::Engine& e = model.engine();
    const auto facts = e.facts();
    return std::any_of(facts.begin(), facts.end(),
                       [&](engine::FactId f) { return e.format(e.atom(f)) == fact; });
  }
  // Everything the model holds, as text, with premise flags: what a preview must not change.
  std::string everything() {
    const engine::Engine& e = model.engine();
    std::vector<std::string> lines;
    for (engine::FactId f : e.facts()) {
      lines.push_back(e.format(e.atom(f)) + (e.is_premise(f) ? " P " : " D ") +
                      e.explain(f).to_string());
    }
    std::sort(lines.begin(), lines.end());
    std::string out = model.to_json();
    for (const std::string& l : lines) out += l;
    for (const ObjectState& o : model.objects()) {
      for (const engine::UpdateRecord& r : model.history(o.id)) out += r.to_string();
    }
    return out;
  }
};

TEST_F(PlannerInterface, PickAndPlaceBuildATowerWhoseRelationsComeFromTheActions) {
  three_blocks();
  ASSERT_TRUE(kb_has("handempty"));
  ASSERT_TRUE(kb_has("clear(obj2)"));
  pick("obj1");
  EXPECT_TRUE(kb_has("holding(obj1)"));
  EXPECT_FALSE(kb_has("handempty"));
  EXPECT_FALSE(kb_has("onTable(obj1)"));
  EXPECT_FALSE(kb_has("clear(obj1)"));
  const engine::ChangeSet placed = place_on("obj1", "obj2");
  EXPECT_TRUE(placed.contains(*model.engine().find_atom("on(obj1, obj2)"), true));
  EXPECT_TRUE(kb_has("handempty"));
  EXPECT_FALSE(kb_has("clear(obj2)"));
  EXPECT_TRUE(kb_has("clear(obj1)"));
  // Why obj1 is on obj2: its pose, a premise the action made.
  const std::string why = model.explain("on(obj1, obj2)");
  EXPECT_THAT(why, testing::HasSubstr("update place_on_sets_the_pose"));
  EXPECT_THAT(why, testing::HasSubstr("place_on(obj1, obj2) from action"));
}

TEST_F(PlannerInterface, AnObservationWhereThePlacedBlockIsConfirmsThePlacement) {
  three_blocks();
  pick("obj1");
  place_on("obj1", "obj2");
  EXPECT_TRUE(kb_has("placed(obj1, obj2, " + engine::Constant(t).to_text() + ")"));
  EXPECT_FALSE(kb_has("placement_confirmed(obj1, obj2)"));
  t += 0.1;
  const engine::ChangeSet seen = see("red", 0.002, 0, 0.075);
  EXPECT_TRUE(seen.contains(*model.engine().find_atom("placement_confirmed(obj1, obj2)"), true));
  EXPECT_FALSE(kb_has("placement_refuted(obj1, obj2)"));
}

TEST_F(PlannerInterface, AnObservationElsewhereRefutesThePlacementAndWins) {
  three_blocks();
  pick("obj1");
  place_on("obj1", "obj2");
  // It slid off, 3 cm aside and down on the table: the recognition matches obj1 and moves it.
  t += 0.1;
  const engine::ChangeSet seen = see("red", 0.03, 0.0, 0.025);
  EXPECT_TRUE(seen.contains(*model.engine().find_atom("placement_refuted(obj1, obj2)"), true));
  EXPECT_FALSE(kb_has("on(obj1, obj2)"));
  EXPECT_TRUE(kb_has("onTable(obj1)"));
  // The history says which observation overrode the action's pose.
  const std::vector<engine::UpdateRecord> h = model.history("obj1");
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.back().update, "recognised_where_placed");
  EXPECT_EQ(h.back().event_source, "linemod_hs");
}

TEST_F(PlannerInterface, APlacedBlockNeverSeenAgainLeavesTheSceneAndThePlacementIsRefuted) {
  three_blocks();
  pick("obj1");
  place_on("obj1", "obj2");
  for (int i = 0; i < 60 && kb_has("in_scene(obj1)"); ++i) {
    see("green", 0, 0);  // obj2 keeps being seen; obj1, on top, never is
    tick(0.25);
  }
  EXPECT_FALSE(kb_has("in_scene(obj1)"));
  EXPECT_TRUE(kb_has("placement_refuted(obj1, obj2)"));
}

TEST_F(PlannerInterface, PickingABlockWithAnotherOnItIsRefused) {
  three_blocks();
  pick("obj1");
  place_on("obj1", "obj2");
  EXPECT_THROW(pick("obj2"), ActionRefused);
  EXPECT_TRUE(kb_has("on(obj1, obj2)"));
  // Taken from under it some other way (the base is gone from the scene), the block on it
  // rests on nothing, and the KB says so.
  const engine::ChangeSet gone = model.preview(Hypothesis{}.retract("in_scene(obj2)"));
  EXPECT_TRUE(gone.contains(*model.engine().find_atom("unsupported(obj1)"), true));
  EXPECT_TRUE(gone.contains(*model.engine().find_atom("placement_refuted(obj1, obj2)"), true));
}

TEST_F(PlannerInterface, AnActionWhoseConditionsDoNotHoldIsRefusedAndChangesNothing) {
  three_blocks();
  const std::string before = everything();
  const std::optional<double> clock = model.engine().now();
  EXPECT_THROW(act({t + 1, PlaceOn{"obj1", "obj2"}}), ActionRefused);  // not held
  EXPECT_THROW(act({t + 1, Pick{"obj9"}}), ActionRefused);             // not in the scene
  EXPECT_EQ(everything(), before);
  EXPECT_EQ(model.engine().now(), clock);
  pick("obj1");
  try {
    pick("obj2");
    ADD_FAILURE() << "a second pick while holding obj1 was taken";
  } catch (const ActionRefused& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("pick(obj2)"));
    EXPECT_THAT(e.what(), testing::HasSubstr("pick_takes_it_out_of_the_scene"));
  }
  EXPECT_THROW(act({std::nan(""), Pick{"obj1"}}), std::invalid_argument);
  EXPECT_THROW(act({t, Pick{""}}), std::invalid_argument);
}

TEST_F(PlannerInterface, AWatchedPreconditionReportsTheChangeThatBrokeIt) {
  three_blocks();
  pick("obj1");
  place_on("obj1", "obj2");
  // The next step, pick obj3 and put it on obj1, needs obj3 and obj1 clear, the hand empty.
  std::vector<WatchUpdate> heard;
  std::vector<engine::ChangeSet> causes;  // the update's cause is valid during the call only
  const std::uint64_t w =
      model.watch("clear(?top), clear(obj3), handempty, on(?top, obj2)", [&](const WatchUpdate& u) {
        heard.push_back(u);
        causes.push_back(*u.cause);
      });
  ASSERT_EQ(model.answers(w).size(), 1U);
  EXPECT_EQ(model.answers(w)[0].at("top"), engine::Constant::symbol("obj1"));
  // An observation that changes nothing the query reads is not reported.
  see("green", 0, 0);
  EXPECT_TRUE(heard.empty());
  // Someone puts a block on obj3 (it is seen there): the precondition stops holding.
  t += 0.1;
  see("white", 0.1, 0, 0.075);
  ASSERT_EQ(heard.size(), 1U);
  EXPECT_EQ(heard[0].watch, w);
  EXPECT_EQ(heard[0].answers, 0U);
  ASSERT_EQ(heard[0].lost.size(), 1U);
  EXPECT_EQ(heard[0].lost[0].at("top"), engine::Constant::symbol("obj1"));
  EXPECT_TRUE(causes[0].contains(*model.engine().find_atom("clear(obj3)"), false));
  model.unwatch(w);
  EXPECT_THROW((void)model.answers(w), std::invalid_argument);
  EXPECT_FALSE(model.engine().find_predicate("watch_1") &&
               !model.engine().facts(*model.engine().find_predicate("watch_1")).empty());
}

TEST_F(PlannerInterface, AWatchThatDoesNotCompileSaysWhereInItsText) {
  try {
    model.watch("clear(?a), on(?a)", [](const WatchUpdate&) {});
    ADD_FAILURE() << "a pattern with the wrong number of arguments was watched";
  } catch (const RuleFileError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("<watch>:3:"));
    EXPECT_THAT(e.what(), testing::HasSubstr("on"));
  }
}

TEST_F(PlannerInterface, AWatchCanBeBuiltInCode) {
  three_blocks();
  int calls = 0;
  engine::Pattern p{"clear", {engine::var("b")}, {}};
  const std::uint64_t w =
      model.watch({engine::Literal::positive(p)}, [&](const WatchUpdate&) { ++calls; });
  EXPECT_EQ(model.answers(w).size(), 3U);
  pick("obj1");
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(model.answers(w).size(), 2U);
}

TEST_F(PlannerInterface, APreviewOfAPlanStepShowsItsEffectsAndChangesNothing) {
  three_blocks();
  const std::string before = everything();
  int heard = 0;
  model.subscribe([&](const engine::ChangeSet&) { ++heard; });
  Hypothesis h;
  h.act({t + 0.1, Pick{"obj1"}}).act({t + 0.2, PlaceOn{"obj1", "obj3"}});
  const engine::ChangeSet would = model.preview(h);
  EXPECT_TRUE(would.contains(*model.engine().find_atom("on(obj1, obj3)"), true));
  EXPECT_TRUE(would.contains(*model.engine().find_atom("clear(obj3)"), false));
  EXPECT_EQ(everything(), before);
  EXPECT_EQ(heard, 0);
  // Committing the same steps changes what the preview said.
  engine::ChangeSet real = act({t + 0.1, Pick{"obj1"}});
  real = engine::ChangeSet::compose(real, act({t + 0.2, PlaceOn{"obj1", "obj3"}}));
  std::set<std::string> a, b;
  for (const engine::Change c : would) a.insert((c.in ? "+" : "-") + model.engine().format(c.atom));
  for (const engine::Change c : real) b.insert((c.in ? "+" : "-") + model.engine().format(c.atom));
  EXPECT_EQ(a, b);
}

TEST_F(PlannerInterface, APreviewOfRemovingTheBaseShowsTheCascadeAndARefusedStepChangesNothing) {
  three_blocks();
  pick("obj1");
  place_on("obj1", "obj2");
  const std::string before = everything();
  const engine::ChangeSet would = model.preview(Hypothesis{}.retract("in_scene(obj2)"));
  EXPECT_TRUE(would.contains(*model.engine().find_atom("on(obj1, obj2)"), false));
  EXPECT_TRUE(would.contains(*model.engine().find_atom("unsupported(obj1)"), true));
  EXPECT_EQ(everything(), before);
  EXPECT_THROW(model.preview(Hypothesis{}.act({t + 1, PlaceOn{"obj3", "obj1"}})), ActionRefused);
  EXPECT_EQ(everything(), before);
}

}  // namespace
}  // namespace scenekb::kb
