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

namespace scenekb::kb {
namespace {

using Relation = std::vector<std::string>;

// The camera at (0, -0.6, 0.5) looking at the origin (x right, y down in the image).
Eigen::Quaterniond looking_at(const Eigen::Vector3d& from, const Eigen::Vector3d& at) {
  const Eigen::Vector3d z = (at - from).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return Eigen::Quaterniond(r);
}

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
  engine::ChangeSet see(const char* color, double x, double y, int level,
                        double similarity = 0.97) {
    Recognition r;
    r.source = "linemod_hs";
    r.type = "cube";
    r.color = color;
    r.size = "small";
    r.position = {x, y, 0.025 + 0.05 * level};
    r.extents = {0.05, 0.05, 0.05};
    r.similarity = similarity;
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
  bool holds(const Relation& r) {
    const auto rs = model.relations();
    return std::find(rs.begin(), rs.end(), r) != rs.end();
  }
};

TEST_F(WorldModelTest, ATowerPlacedBlockByBlockKeepsEveryBlockAndEveryOn) {
  look_at({0, 0, 0});
  const char* colors[] = {"red", "green", "blue", "yellow", "white", "black"};
  for (int level = 0; level < 6; ++level) {
    // The new top block is seen; the ones below it are covered, and never recognised again.
    see(colors[level], 0.001 * level, 0, level);
    for (int i = 0; i < 5; ++i) tick();
  }
  const auto objects = model.objects();
  ASSERT_EQ(objects.size(), 6U);
  for (int level = 1; level < 6; ++level) {
    EXPECT_TRUE(holds({"on", "obj" + std::to_string(level + 1), "obj" + std::to_string(level)}))
        << "level " << level;
  }
  EXPECT_TRUE(holds({"onTable", "obj1"}));
  for (const ObjectState& o : objects) EXPECT_TRUE(o.in_scene) << o.id;
  // Covered blocks are exempt: they kept their first confidence.
  EXPECT_EQ(object("obj1")->confidence, 50);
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
  const std::string why = model.explain("in_scene(obj1)");
  EXPECT_THAT(why, ::testing::HasSubstr("update recognised on recognition(linemod_hs, cube, red"));
  // Asking about an id that does not exist yet changes nothing, not even the next id.
  EXPECT_EQ(model.explain("in_scene(obj2)"), "in_scene(obj2) does not hold\n");
  // A green one is new.
  see("green", -0.2, 0.1, 0);
  EXPECT_EQ(model.objects().size(), 2U);
  ASSERT_NE(object("obj2"), nullptr);
  EXPECT_EQ(object("obj2")->color, "green");
}

TEST_F(WorldModelTest, ARecognitionOfAnotherColourNextToAnObjectIsAnotherObject) {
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

TEST_F(WorldModelTest, TheKBExportsAsJsonForAPlanner) {
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  see("blue", 0, 0, 1);
  const std::string json = model.to_json();
  EXPECT_THAT(json, ::testing::HasSubstr(R"("id":"obj1","type":"cube","color":"red")"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"(["on","obj2","obj1"])"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"(["onTable","obj1"])"));
}

TEST_F(WorldModelTest, ListenersGetEveryChangeSet) {
  std::size_t calls = 0;
  model.subscribe([&](const engine::ChangeSet& cs) { calls += cs.empty() ? 0 : 1; });
  look_at({0, 0, 0});
  see("red", 0, 0, 0);
  EXPECT_EQ(calls, 2U);
}

TEST(WorldModelRules, AFileWithoutTheEventsItNeedsIsRefusedWithTheReason) {
  EXPECT_THROW(WorldModel(SCENEKB_SOURCE_DIR "/tests/rules/clock/rules.yaml"), RuleFileError);
  try {
    WorldModel m(SCENEKB_SOURCE_DIR "/tests/rules/clock/rules.yaml");
  } catch (const RuleFileError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("needs the event 'recognition' with 15"));
  }
}

}  // namespace
}  // namespace scenekb::kb
