// The world model on rules/tabletop.yaml, fed observations as perception would: stacking,
// covered blocks that stay, the head turning away, identity of a block put back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include "scenekb/kb/world_model.h"
#include "tabletop_test_support.h"

namespace scenekb::kb {
namespace {

using test::looking_at;
using test::relation_words;
using test::Words;

class WorldModelTest : public ::testing::Test {
 protected:
  WorldModel model{SCENEKB_TABLETOP_RULES};
  double t = 0;

  engine::ChangeSet look_at(const Eigen::Vector3d& target) {
    CameraPose c;
    c.position = {0, -0.6, 0.5};
    c.orientation = looking_at(c.position, target);
    return model.observe(Observation{t, c});
  }
  engine::ChangeSet see(const char* color, double x, double y, int level, double similarity = 0.97,
                        double lift = 0) {
    Recognition r;
    r.source = "linemod_hs";
    r.type = "cube";
    r.color = color;
    r.size = "small";
    r.position = {x, y, 0.025 + 0.05 * level + lift};
    r.extents = {0.05, 0.05, 0.05};
    r.similarity = similarity;
    return model.observe(Observation{t, r});
  }
  // Plain LINE-MOD: no HS histogram, so it cannot tell the colour.
  engine::ChangeSet see_without_color(double x, double y) {
    Recognition r;
    r.source = "linemod";
    r.type = "cube";
    r.color = "unknown";
    r.size = "small";
    r.position = {x, y, 0.025};
    r.extents = {0.05, 0.05, 0.05};
    r.similarity = 0.97;
    return model.observe(Observation{t, r});
  }
  engine::ChangeSet tick(double dt = 0.1) {
    t += dt;
    return model.observe(Observation{t, Tick{}});
  }
  const ObjectState* object(const std::string& id) {
    static std::vector<ObjectState> objects;
    objects = model.objects();
    auto it = std::find_if(objects.begin(), objects.end(), [&](auto& o) { return o.id == id; });
    return it == objects.end() ? nullptr : &*it;
  }
  bool holds(const Words& r) {
    const auto rs = relation_words(model);
    return std::find(rs.begin(), rs.end(), r) != rs.end();
  }
  // Any fact of the KB, written as `explain` writes it: "occluded(obj1)".
  bool kb_has(const std::string& fact) {
    const engine::Engine& e = model.engine();
    const auto facts = e.facts();
    return std::any_of(facts.begin(), facts.end(),
                       [&](engine::FactId f) { return e.format(e.atom(f)) == fact; });
  }
};

class Towers : public WorldModelTest, public ::testing::WithParamInterface<int> {};

TEST_P(Towers, PlacedBlockByBlockKeepEveryBlockAndEveryOnAndLoseOnlyTheirTop) {
  const int height = GetParam();
  look_at({0, 0, 0});
  const char* colors[] = {"red", "green", "blue", "yellow", "white", "black"};
  for (int level = 0; level < height; ++level) {
    // The new top block is seen; the ones below it are covered, and never recognised again.
    see(colors[level], 0.001 * level, 0, level);
    for (int i = 0; i < 5; ++i) tick();
  }
  const auto objects = model.objects();
  ASSERT_EQ(objects.size(), static_cast<std::size_t>(height));
  for (int level = 1; level < height; ++level) {
    EXPECT_TRUE(holds({"on", "obj" + std::to_string(level + 1), "obj" + std::to_string(level)}))
        << "level " << level;
  }
  EXPECT_TRUE(holds({"onTable", "obj1"}));
  for (const ObjectState& o : objects) EXPECT_TRUE(o.in_scene) << o.id;
  // Covered blocks are exempt: they kept their first confidence.
  EXPECT_EQ(object("obj1")->confidence, 50);
  // The top is taken away: unseen, it leaves; the one below is uncovered, and the rest stay.
  const std::string top = "obj" + std::to_string(height);
  const std::string below = "obj" + std::to_string(height - 1);
  for (int i = 0; i < 20 && object(top)->in_scene; ++i) tick(0.5);
  EXPECT_FALSE(object(top)->in_scene);
  EXPECT_FALSE(holds({"on", top, below}));
  for (int level = 1; level < height - 1; ++level) {
    EXPECT_TRUE(holds({"on", "obj" + std::to_string(level + 1), "obj" + std::to_string(level)}));
  }
  for (int level = 1; level < height; ++level) {
    EXPECT_TRUE(object("obj" + std::to_string(level))->in_scene) << level;
  }
}

INSTANTIATE_TEST_SUITE_P(TwoToSix, Towers, ::testing::Range(2, 7));

// Seen boxes fall short of the contact where the camera cannot see (the top of a box under an
// overhang, the bottom of a box whose lowest rows went to the box below): the `supported`
// rule puts an object that rests on nothing on the highest object just below it.
TEST_F(WorldModelTest, ABlockAGapAboveAnotherThatRestsOnNothingElseIsOnIt) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  see("blue", 0.01, 0, 1, 0.97, 0.025);  // its bottom 2.5 cm above the red one's top
  tick();
  EXPECT_TRUE(holds({"on", "obj2", "obj1"}));
  EXPECT_FALSE(kb_has("rests_on(obj2, obj1)"));  // not by contact
  EXPECT_TRUE(kb_has("occluded(obj1)"));
}

TEST_F(WorldModelTest, ABlockFarAboveAnotherOrBesideItIsOnNothing) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  see("blue", 0, 0, 1, 0.97, 0.06);      // 6 cm above: beyond support_gap, held, not resting
  see("green", 0.12, 0, 1, 0.97, 0.01);  // beside the red one, footprints 7 cm apart
  tick();
  EXPECT_FALSE(holds({"on", "obj2", "obj1"}));
  EXPECT_FALSE(holds({"on", "obj3", "obj1"}));
  EXPECT_FALSE(kb_has("occluded(obj1)"));
}

TEST_F(WorldModelTest, ABlockInContactIsOnWhatItTouchesNotOnAHigherNeighbour) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  see("green", 0.07, 0, 0, 0.97, 0.02);  // a taller neighbour: its top 2 cm above the red one's
  see("blue", 0.02, 0, 1);               // on the red one, its footprint 1 cm from the green one
  tick();
  EXPECT_TRUE(holds({"on", "obj3", "obj1"}));
  EXPECT_FALSE(holds({"on", "obj3", "obj2"}));
}

TEST_F(WorldModelTest, RemovingTheTopMakesTheBlockBelowExpectedAgain) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  see("blue", 0, 0, 1);
  tick();
  EXPECT_TRUE(holds({"on", "obj2", "obj1"}));
  // The top goes: no longer recognised, it loses confidence while expected, and leaves.
  for (int i = 0; i < 20 && object("obj2")->in_scene; ++i) tick(0.5);
  ASSERT_NE(object("obj2"), nullptr);  // remembered
  EXPECT_FALSE(object("obj2")->in_scene);
  EXPECT_FALSE(holds({"on", "obj2", "obj1"}));
  // The block below is expected again: unseen, it loses confidence too.
  const double before = object("obj1")->confidence;
  tick(1.0);
  EXPECT_LT(object("obj1")->confidence, before);
}

TEST_F(WorldModelTest, ABlockOutOfViewStaysUnchangedAndIsUpdatedWhenItReturns) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  tick();
  ASSERT_TRUE(object("obj1")->in_view);
  look_at({1.5, 0, 0});  // the head turns away
  EXPECT_FALSE(object("obj1")->in_view);
  for (int i = 0; i < 20; ++i) tick(0.5);
  EXPECT_TRUE(object("obj1")->in_scene);
  EXPECT_EQ(object("obj1")->confidence, 50);
  look_at({0, 0, 0});  // back: its time out of view is no evidence against it
  tick(0.1);
  EXPECT_EQ(object("obj1")->confidence, 50);
  see("red", 0.002, 0, 0);
  EXPECT_EQ(object("obj1")->confidence, 60);
  EXPECT_NEAR(object("obj1")->position.x(), 0.002, 1e-12);
}

TEST_F(WorldModelTest, ABlockPutBackGetsItsOldIdAndANewOneANewId) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  // Taken away: unseen, it leaves the scene.
  for (int i = 0; i < 20 && object("obj1")->in_scene; ++i) tick(0.5);
  ASSERT_FALSE(object("obj1")->in_scene);
  // Put back elsewhere: the same kind of block is the remembered one.
  see("red", 0.2, 0.1, 0);
  EXPECT_TRUE(object("obj1")->in_scene);
  EXPECT_EQ(model.objects().size(), 1U);
  // Why: the remembered alternative of `recognised`, on that recognition, and what it saw.
  const std::string why = model.explain("in_scene(obj1)");
  EXPECT_THAT(why, ::testing::HasSubstr("update recognised, else 1 (at "));
  EXPECT_THAT(why, ::testing::HasSubstr("on recognition(linemod_hs, cube, red"));
  EXPECT_THAT(why, ::testing::HasSubstr("from linemod_hs at t="));
  EXPECT_THAT(why, ::testing::HasSubstr("saw same_remembered(obj1)"));
  // Asking about an id that does not exist yet changes nothing, not even the next id.
  EXPECT_EQ(model.explain("in_scene(obj2)"), "in_scene(obj2) does not hold\n");
  // A green one is new.
  see("green", -0.2, 0.1, 0);
  EXPECT_EQ(model.objects().size(), 2U);
  ASSERT_NE(object("obj2"), nullptr);
  EXPECT_EQ(object("obj2")->color, "green");
}

TEST_F(WorldModelTest, ARecognitionOfAnotherColorNextToAnObjectIsAnotherObject) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  see("blue", 0.01, 0, 0);  // within the match radius, but blue is not red
  EXPECT_EQ(model.objects().size(), 2U);
  EXPECT_EQ(object("obj1")->confidence, 50);
  see("red", 0.005, 0, 0);  // the red one again
  EXPECT_EQ(object("obj1")->confidence, 60);
}

// The paper's with/without comparison (Algorithm 2): a row of six touching blocks whose
// recognition drops out while segments keep arriving.
int blocks_left_in_a_row_seen_only_by_segments(WorldModel& model) {
  double t = 0;
  CameraPose c;
  c.position = {0, -0.6, 0.5};
  c.orientation = looking_at(c.position, {0, 0, 0});
  model.observe(Observation{t, c});
  for (int i = 0; i < 6; ++i) {
    Recognition r;
    r.source = "linemod_hs";
    r.type = "cube";
    r.color = "red";
    r.size = "small";
    r.position = {0.05 * (i - 2.5), 0, 0.025};  // touching: 5 cm cubes 5 cm apart
    r.extents = {0.05, 0.05, 0.05};
    r.similarity = 0.97;
    model.observe(Observation{t, r});
  }
  for (int frame = 0; frame < 40; ++frame) {
    t += 0.5;
    for (int i = 0; i < 6; ++i) {
      Segment s;
      s.centroid = {0.05 * (i - 2.5), 0, 0.025};
      s.extents = {0.052, 0.052, 0.052};
      s.points = 700;
      model.observe(Observation{t, s});
    }
    model.observe(Observation{t, Tick{}});
  }
  int in_scene = 0;
  for (const ObjectState& o : model.objects()) in_scene += o.in_scene ? 1 : 0;
  return in_scene;
}

TEST(WorldModelSegmentation, SegmentsKeepARowOfTouchingBlocksAndWithoutTheRuleTheyGo) {
  WorldModel with(SCENEKB_TABLETOP_RULES);
  EXPECT_EQ(blocks_left_in_a_row_seen_only_by_segments(with), 6);
  // The same rule file with the segmentation exemption switched off.
  std::ifstream in(SCENEKB_TABLETOP_RULES);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto begin = text.find("  segment_counts_as_detection:");
  const auto end = text.find("  unseen_loses_confidence:");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  text.erase(begin, end - begin);
  const std::filesystem::path copy =
      std::filesystem::temp_directory_path() /
      ("scenekb_tabletop_without_segments_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(copy) << text;
  WorldModel without(copy.string());
  EXPECT_LT(blocks_left_in_a_row_seen_only_by_segments(without), 6);
  std::filesystem::remove(copy);
}

// A frame as perception would give it: the camera, a segment for each block on the table,
// then a recognition of each (segments come first, so a block put back is an unknown object
// for a moment), then a tick.
struct Block {
  const char* color;
  const char* size;
  double x, y;
  double side() const { return std::string(size) == "large" ? 0.08 : 0.05; }
};

class Episode {
 public:
  explicit Episode(WorldModel& model) : model_(model) {}
  void frame(const std::vector<Block>& on_table, double dt = 0.5) {
    t_ += dt;
    CameraPose c;
    c.position = {0, -0.6, 0.5};
    c.orientation = looking_at(c.position, {0, 0, 0});
    model_.observe(Observation{t_, c});
    for (const Block& b : on_table) {
      Segment s;
      s.centroid = {b.x, b.y, b.side() / 2};
      s.extents = Eigen::Vector3d::Constant(b.side() + 0.004);
      s.points = 600;
      model_.observe(Observation{t_, s});
    }
    for (const Block& b : on_table) {
      Recognition r;
      r.source = "linemod_hs";
      r.type = "cube";
      r.color = b.color;
      r.size = b.size;
      r.position = {b.x, b.y, b.side() / 2};
      r.extents = Eigen::Vector3d::Constant(b.side());
      r.similarity = 0.97;
      model_.observe(Observation{t_, r});
    }
    model_.observe(Observation{t_, Tick{}});
  }
  // Frames until nothing changes in which objects are in the scene (a removed block leaves).
  void settle(const std::vector<Block>& on_table) {
    for (int i = 0; i < 20; ++i) frame(on_table);
  }

 private:
  WorldModel& model_;
  double t_ = 0;
};

// Which object is at (x, y) in the scene, or "" if none.
std::string id_at(const WorldModel& model, double x, double y) {
  for (const ObjectState& o : model.objects()) {
    if (o.in_scene && std::hypot(o.position.x() - x, o.position.y() - y) < 0.01) return o.id;
  }
  return "";
}

std::vector<std::string> ids_in_scene(const WorldModel& model) {
  std::vector<std::string> out;
  for (const ObjectState& o : model.objects()) {
    if (o.in_scene) out.push_back(o.id);
  }
  return out;
}

// The paper's Fig. 7: small and large, blue and green cubes; two removed; one of those and a
// third removed and put back; all put back in other places. Each keeps its id by its colour
// and size; a red cube, never seen, is new.
TEST(WorldModelFig7, ReturningCubesGetTheirOldIdsAndANewCubeANewId) {
  engine::EngineOptions options;
  options.history_length = 1000;  // the whole episode
  WorldModel model(SCENEKB_TABLETOP_RULES, options);
  Episode episode(model);
  const Block small_blue{"blue", "small", -0.15, 0.0};
  const Block small_green{"green", "small", -0.05, 0.0};
  const Block large_blue{"blue", "large", 0.05, 0.0};
  const Block large_green{"green", "large", 0.15, 0.0};
  // (a) all four: each gets an id.
  episode.settle({small_blue, small_green, large_blue, large_green});
  const std::string sb = id_at(model, -0.15, 0);
  const std::string sg = id_at(model, -0.05, 0);
  const std::string lb = id_at(model, 0.05, 0);
  const std::string lg = id_at(model, 0.15, 0);
  ASSERT_THAT((std::vector<std::string>{sb, sg, lb, lg}),
              ::testing::UnorderedElementsAre("obj1", "obj2", "obj3", "obj4"));
  // (b) the small green and the large blue are removed: they leave the scene.
  episode.settle({small_blue, large_green});
  EXPECT_THAT(ids_in_scene(model), ::testing::UnorderedElementsAre(sb, lg));
  // (c) the large green is removed, then the large blue is put back where the small green was.
  episode.settle({small_blue});
  EXPECT_THAT(ids_in_scene(model), ::testing::UnorderedElementsAre(sb));
  episode.settle({small_blue, {"blue", "large", -0.05, 0.0}});
  EXPECT_EQ(id_at(model, -0.05, 0), lb);
  // (d) the two others back too, in other places, and a red cube that was never there.
  episode.settle({small_blue,
                  {"blue", "large", -0.05, 0.0},
                  {"green", "large", -0.15, 0.15},
                  {"green", "small", 0.05, 0.15},
                  {"red", "small", 0.2, -0.1}});
  EXPECT_EQ(id_at(model, -0.15, 0.0), sb);
  EXPECT_EQ(id_at(model, -0.05, 0.0), lb);
  EXPECT_EQ(id_at(model, -0.15, 0.15), lg);
  EXPECT_EQ(id_at(model, 0.05, 0.15), sg);
  EXPECT_THAT(id_at(model, 0.2, -0.1), ::testing::Not(::testing::AnyOf(sb, sg, lb, lg, "")));
  EXPECT_EQ(model.objects().size(), 5U);  // no unknown object left behind
  // Why each has its id: the alternative of `recognised` that decided, and what it saw.
  for (const std::string& id : {sg, lg, lb}) {
    const std::string why = model.explain("in_scene(" + id + ")");
    EXPECT_THAT(why, ::testing::HasSubstr("update recognised, else 1")) << id;
    EXPECT_THAT(why, ::testing::HasSubstr("saw same_remembered(" + id + ")")) << id;
  }
  // The red cube: its segment came first and made an unknown object, which the recognition
  // then resolved.
  const std::string red = id_at(model, 0.2, -0.1);
  EXPECT_THAT(model.explain("object(" + red + ")"),
              ::testing::HasSubstr("update segment_counts_as_detection, else 1"));
  const std::vector<engine::UpdateRecord> red_history = model.history(red);
  ASSERT_FALSE(red_history.empty());
  EXPECT_EQ(red_history[0].update, "segment_counts_as_detection");
  const auto resolved = std::find_if(red_history.begin(), red_history.end(),
                                     [](const auto& r) { return r.update == "recognised"; });
  ASSERT_NE(resolved, red_history.end());
  EXPECT_EQ(resolved->alternative, 2U);
  EXPECT_THAT(resolved->conditions, ::testing::Contains("unknown_here(" + red + ")"));
  // What happened to the small green cube: it left the scene in (b), and came back in (d).
  std::vector<std::string> updates;
  for (const engine::UpdateRecord& r : model.history(sg)) updates.push_back(r.update);
  EXPECT_THAT(updates, ::testing::Contains("unseen_leaves_the_scene"));
  EXPECT_EQ(updates.back(), "recognised");
}

// The segment of a small cube standing on the table at (x, y).
Segment block_segment(double x, double y, long points) {
  Segment s;
  s.centroid = {x, y, 0.025};
  s.extents = {0.05, 0.05, 0.05};
  s.points = points;
  return s;
}

TEST(WorldModelUnknownObjects, ASegmentNothingExplainsIsAnUnknownObjectUntilARecognitionSaysWhat) {
  WorldModel model(SCENEKB_TABLETOP_RULES);
  Episode episode(model);
  episode.frame({});  // the camera looks at the table
  // Only segments: something is there, in relations like any object.
  const Segment s = block_segment(0.1, 0, 600);
  model.observe(Observation{0.5, s});
  ASSERT_EQ(model.objects().size(), 1U);
  const ObjectState unknown = model.objects()[0];
  EXPECT_EQ(unknown.type, "unknown");
  EXPECT_TRUE(unknown.in_scene);
  EXPECT_THAT(relation_words(model), ::testing::Contains(Words{"onTable", unknown.id}));
  // The same segment again explains it: no second object.
  model.observe(Observation{0.6, s});
  EXPECT_EQ(model.objects().size(), 1U);
  // A recognition there resolves it: same id, now a red cube.
  episode.frame({{"red", "small", 0.1, 0}});
  ASSERT_EQ(model.objects().size(), 1U);
  EXPECT_EQ(model.objects()[0].id, unknown.id);
  EXPECT_EQ(model.objects()[0].type, "cube");
  EXPECT_EQ(model.objects()[0].color, "red");
  EXPECT_EQ(model.objects()[0].size, "small");
}

TEST(WorldModelUnknownObjects, ASmallSegmentOrOneOutsideTheNarrowedViewIsNoObject) {
  WorldModel model(SCENEKB_TABLETOP_RULES);
  Episode episode(model);
  episode.frame({});
  model.observe(Observation{0.5, block_segment(0.1, 0, 20)});  // below $min_segment_points
  EXPECT_TRUE(model.objects().empty());
  // At the image's edge, outside the field of view narrowed by $view_margin_deg: there it
  // would not be expected, so it could never be missed and go.
  model.observe(Observation{0.5, block_segment(0.43, 0, 600)});
  EXPECT_TRUE(model.objects().empty());
  model.observe(Observation{0.5, block_segment(0.1, 0, 600)});  // the control: inside
  EXPECT_EQ(model.objects().size(), 1U);
}

TEST(WorldModelUnknownObjects, ABlockPushedOffItsPlaceLeavesNoUnknownObjectBehind) {
  WorldModel model(SCENEKB_TABLETOP_RULES);
  Episode episode(model);
  for (int i = 0; i < 3; ++i) episode.frame({{"red", "small", 0.0, 0.0}});
  // Pushed 3 cm: the first segment there explains nothing (the centre it knows is outside
  // it) and makes an unknown object; the recognition that follows is of the red block.
  for (int i = 0; i < 20; ++i) episode.frame({{"red", "small", 0.03, 0.0}});
  ASSERT_EQ(model.objects().size(), 1U);
  EXPECT_EQ(model.objects()[0].color, "red");
  EXPECT_NEAR(model.objects()[0].position.x(), 0.03, 1e-9);
  EXPECT_THAT(relation_words(model), ::testing::ElementsAre(Words{"onTable", "obj1"}));
}

TEST(WorldModelUnknownObjects, AnUnknownObjectThatGoesIsForgottenNotRemembered) {
  WorldModel model(SCENEKB_TABLETOP_RULES);
  Episode episode(model);
  const Segment s = block_segment(0.1, 0, 600);
  episode.frame({});
  model.observe(Observation{0.5, s});
  ASSERT_EQ(model.objects().size(), 1U);
  episode.settle({});  // in view, never segmented again
  EXPECT_TRUE(model.objects().empty());
}

TEST(WorldModelUnknownObjects, ARememberedBlockPutBackIsItselfNotTheUnknownObjectItsSegmentMade) {
  WorldModel model(SCENEKB_TABLETOP_RULES);
  Episode episode(model);
  episode.settle({{"red", "small", 0.0, 0.0}, {"green", "small", 0.15, 0.0}});
  ASSERT_EQ(model.objects().size(), 2U);
  const std::string red = id_at(model, 0.0, 0.0);
  const std::string green = id_at(model, 0.15, 0.0);
  episode.settle({});
  ASSERT_TRUE(ids_in_scene(model).empty());
  // Back elsewhere: their segments come first and make unknown objects, which give way.
  episode.frame({{"red", "small", 0.1, 0.1}, {"green", "small", -0.1, 0.1}});
  EXPECT_EQ(id_at(model, 0.1, 0.1), red);
  EXPECT_EQ(id_at(model, -0.1, 0.1), green);
  EXPECT_EQ(model.objects().size(), 2U);
  // Each unknown object is recorded as the one it was (obj3 and obj4: the segments' order).
  EXPECT_THAT(model.explain("resolved_from(" + red + ", obj3)"),
              ::testing::HasSubstr("update unknown_gives_way"));
  EXPECT_THAT(model.explain("resolved_from(" + green + ", obj4)"),
              ::testing::HasSubstr("update unknown_gives_way"));
}

TEST_F(WorldModelTest, ARecognitionNamesAColorThatWasUnknown) {
  look_at({0, 0, 0});
  see_without_color(0, 0);
  EXPECT_EQ(object("obj1")->color, "unknown");
  see("red", 0.002, 0, 0);
  EXPECT_EQ(model.objects().size(), 1U);
  EXPECT_EQ(object("obj1")->color, "red");
  see("blue", 0.002, 0, 0);  // now known: blue is another object
  EXPECT_EQ(model.objects().size(), 2U);
}

// The runner reports plain LINE-MOD (colour unknown) before LINE-MOD&HS on a frame: a
// remembered red cube recognised first by plain LINE-MOD is that cube, not a new one.
TEST_F(WorldModelTest, ACubePutBackTwentyTimesAndSeenFirstWithoutItsColorStaysOneCube) {
  look_at({0, 0, 0});
  for (int cycle = 0; cycle < 20; ++cycle) {
    for (int frame = 0; frame < 3; ++frame) {
      see_without_color(0, 0);
      see("red", 0, 0, 0);
      tick();
    }
    ASSERT_EQ(model.objects().size(), 1U) << "cycle " << cycle;
    EXPECT_EQ(object("obj1")->color, "red");
    EXPECT_TRUE(object("obj1")->in_scene);
    for (int frame = 0; frame < 40 && object("obj1")->in_scene; ++frame) tick();
    ASSERT_FALSE(object("obj1")->in_scene) << "cycle " << cycle;
  }
}

// A relation a user adds in a file of their own that includes the tabletop rules reaches
// relations() and the JSON export once it is exported, numbers as numbers.
// Names are values in ObjectState and the JSON: a type the rule language would have to quote
// (`'lego-2x2'`) is the detector's own word there.
TEST_F(WorldModelTest, NamesAreKeptAsTheDetectorGaveThem) {
  look_at({0, 0, 0});
  Recognition r;
  r.source = "test";
  r.type = "lego-2x2";
  r.color = "dark red";
  r.size = "123";
  r.position = {0, 0, 0.025};
  r.extents = {0.05, 0.05, 0.05};
  r.similarity = 1;
  model.observe(Observation{t, r});
  ASSERT_EQ(model.objects().size(), 1U);
  const ObjectState o = model.objects().front();
  EXPECT_EQ(o.type, "lego-2x2");
  EXPECT_EQ(o.color, "dark red");
  EXPECT_EQ(o.size, "123");
  EXPECT_EQ(model.object(o.id)->type, "lego-2x2");
  EXPECT_THAT(model.to_json(),
              ::testing::HasSubstr(R"("type":"lego-2x2","color":"dark red","size":"123")"));
}

// A copy of rules/tabletop.yaml with one parameter's value replaced, in a file of its own.
class RuleFileCopy {
 public:
  explicit RuleFileCopy(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("scenekb_" + name + "_" + std::to_string(::getpid()) + ".yaml")) {
    std::ifstream in(SCENEKB_TABLETOP_RULES);
    text_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    write();
  }
  ~RuleFileCopy() { std::filesystem::remove(path_); }
  RuleFileCopy(const RuleFileCopy&) = delete;
  RuleFileCopy& operator=(const RuleFileCopy&) = delete;

  // `  name: old` becomes `  name: value`.
  void set(const std::string& param, const std::string& value) {
    const std::string key = "\n  " + param + ": ";
    const auto at = text_.find(key);
    ASSERT_NE(at, std::string::npos) << param;
    const auto begin = at + key.size();
    text_.replace(begin, text_.find_first_of(" \n", begin) - begin, value);
    write();
  }
  [[nodiscard]] std::string path() const { return path_.string(); }

 private:
  void write() { std::ofstream(path_) << text_; }
  std::filesystem::path path_;
  std::string text_;
};

TEST(WorldModelRuleEdits, EditingAToleranceInACopyOfTheRuleFileChangesTheRelations) {
  const auto near_pairs = [](const WorldModel& m) {
    int n = 0;
    for (const Relation& r : m.relations()) n += r.name == "near" ? 1 : 0;
    return n;
  };
  WorldModel original(SCENEKB_TABLETOP_RULES);
  Episode a(original);
  a.settle({{"red", "small", 0.0, 0.0}, {"blue", "small", 0.07, 0.0}});  // a 2 cm gap
  EXPECT_EQ(near_pairs(original), 2);                                    // both ways
  RuleFileCopy copy("near_tolerance");
  copy.set("near_distance", "0.01");
  WorldModel edited(copy.path());
  Episode b(edited);
  b.settle({{"red", "small", 0.0, 0.0}, {"blue", "small", 0.07, 0.0}});
  EXPECT_EQ(near_pairs(edited), 0);
  EXPECT_EQ(edited.objects().size(), 2U);
}

TEST(WorldModelRuleEdits, AReloadDuringAnEpisodeChangesOnlyWhatTheEditTouches) {
  RuleFileCopy copy("live_reload");
  WorldModel model(copy.path());
  Episode episode(model);
  const std::vector<Block> scene = {{"red", "small", 0.0, 0.0}, {"blue", "small", 0.07, 0.0}};
  episode.settle(scene);
  const std::vector<ObjectState> before = model.objects();
  ASSERT_THAT(relation_words(model), ::testing::Contains(Words{"near", "obj1", "obj2"}));
  // Edited while running: near needs a 1 cm gap now.
  copy.set("near_distance", "0.01");
  const rules::LiveRules::Result reloaded = model.reload();
  ASSERT_TRUE(reloaded.applied);
  std::vector<std::string> changed;
  for (engine::Change c : reloaded.changes) {
    changed.push_back((c.in ? "+" : "-") + model.engine().format(c.atom));
  }
  EXPECT_THAT(changed, ::testing::UnorderedElementsAre("-near(obj1, obj2)", "-near(obj2, obj1)"));
  // Everything else as it was: ids, attributes, confidence; and the episode goes on.
  const std::vector<ObjectState> after = model.objects();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].id, before[i].id);
    EXPECT_EQ(after[i].color, before[i].color);
    EXPECT_EQ(after[i].confidence, before[i].confidence);
  }
  episode.settle(scene);
  EXPECT_THAT(relation_words(model),
              ::testing::Not(::testing::Contains(Words{"near", "obj1", "obj2"})));
  EXPECT_EQ(model.objects().size(), 2U);
}

TEST(WorldModelRuleEdits, AReloadThatBringsAnObjectIntoViewRestartsItsClockLikeAHeadTurn) {
  RuleFileCopy copy("reload_view");
  copy.set("view_far", "0.5");  // the camera is 0.78 m from the block: out of view
  WorldModel model(copy.path());
  Episode episode(model);
  episode.frame({{"red", "small", 0.0, 0.0}});
  for (int i = 0; i < 6; ++i) episode.frame({});  // 3 s unseen, but not expected
  ASSERT_FALSE(model.objects()[0].in_view);
  ASSERT_EQ(model.objects()[0].confidence, 50);
  copy.set("view_far", "2.0");
  ASSERT_TRUE(model.reload().applied);
  ASSERT_TRUE(model.objects()[0].in_view);
  // Expected from the reload on: the grace time starts now, not 3 s ago.
  episode.frame({});
  EXPECT_EQ(model.objects()[0].confidence, 50);
  EXPECT_THAT(model.history("obj1").back().event, ::testing::StartsWith("+expected(obj1)"));
}

TEST_F(WorldModelTest, TheKBExportsAsJsonForAPlanner) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  see("blue", 0, 0, 1);
  const std::string json = model.to_json();
  EXPECT_THAT(json, ::testing::HasSubstr(R"({"schema":"scenekb.state","version":1,)"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"("id":"obj1","type":"cube","color":"red")"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"({"name":"on","args":["obj2","obj1"]})"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"({"name":"onTable","args":["obj1"]})"));
}

TEST_F(WorldModelTest, ListenersGetEveryChangeSet) {
  std::size_t calls = 0;
  model.subscribe([&](const engine::ChangeSet& cs) { calls += cs.empty() ? 0 : 1; });
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  EXPECT_EQ(calls, 2U);
}

}  // namespace
}  // namespace scenekb::kb
