// Scoring a KB against the table: blocks matched to KB objects one to one, nearest pairs
// first, within 3 cm; right attributes are the block's model's; the rest of the KB's
// objects in the scene are extra; per frame, which source saw which block.
#include <gtest/gtest.h>

#include "scenekb/perception/episode_score.h"

namespace scenekb::perception {
namespace {

ObjectModel model(const std::string& name, const std::string& color, const std::string& size) {
  ObjectModel m;
  m.name = name;
  m.type = "cube";
  m.color = color;
  m.size = size;
  return m;
}

PlacedObject placed(const std::string& name, const std::string& model, double x) {
  PlacedObject p;
  p.name = name;
  p.model = model;
  p.position = Eigen::Vector3d(x, 0, 0.025);
  return p;
}

kb::ObjectState object(const std::string& id, double x, const std::string& color,
                       bool in_scene = true) {
  kb::ObjectState o;
  o.id = id;
  o.type = "cube";
  o.color = color;
  o.size = "small";
  o.position = Eigen::Vector3d(x, 0, 0.025);
  o.in_scene = in_scene;
  return o;
}

const std::vector<ObjectModel> kModels = {model("cube_red", "red", "small"),
                                          model("cube_blue", "blue", "small")};

TEST(EpisodeScore, NearestPairsAreMatchedFirstAndEachObjectOnce) {
  // Blocks 5 cm apart; one KB object between them, nearer b; another near a.
  const std::vector<PlacedObject> truth = {placed("a", "cube_red", 0.0),
                                           placed("b", "cube_blue", 0.05)};
  const KbScore s =
      score_kb(truth, kModels, {object("obj1", 0.04, "blue"), object("obj2", 0.02, "red")});
  ASSERT_EQ(s.blocks.size(), 2U);
  EXPECT_EQ(s.blocks[1].kb_id, "obj1");  // 1 cm: the nearest pair
  EXPECT_EQ(s.blocks[0].kb_id, "obj2");  // 2 cm: obj1 is taken
  EXPECT_TRUE(s.blocks[0].right);
  EXPECT_TRUE(s.blocks[1].right);
  EXPECT_EQ(s.found(), 2U);
  EXPECT_EQ(s.right(), 2U);
  EXPECT_TRUE(s.extra.empty());
}

TEST(EpisodeScore, WrongColoursAreFoundButNotRightAndFarOrSpareObjectsAreExtra) {
  const std::vector<PlacedObject> truth = {placed("a", "cube_red", 0.0)};
  const KbScore s = score_kb(truth, kModels,
                             {object("obj1", 0.005, "blue"), object("obj2", 0.01, "red"),
                              object("obj3", 0.5, "red"), object("gone", 0.0, "red", false)});
  EXPECT_EQ(s.blocks[0].kb_id, "obj1");
  EXPECT_FALSE(s.blocks[0].right);
  EXPECT_EQ(s.extra, (std::vector<std::string>{"obj2", "obj3"}));  // a remembered one is not
}

TEST(EpisodeScore, NothingWithinThreeCentimetresIsNotFound) {
  const KbScore s =
      score_kb({placed("a", "cube_red", 0.0)}, kModels, {object("obj1", 0.031, "red")});
  EXPECT_FALSE(s.blocks[0].kb_id);
  EXPECT_EQ(s.found(), 0U);
  EXPECT_EQ(s.extra.size(), 1U);
}

TEST(EpisodeScore, ClutterIsMatchedButNotCountedAsABlock) {
  const KbScore s = score_kb({placed("a", "cube_red", 0.0), placed("box", "", 0.2)}, kModels,
                             {object("obj1", 0.0, "red"), object("obj2", 0.2, "unknown")});
  EXPECT_EQ(s.modelled(), 1U);
  EXPECT_EQ(s.found(), 1U);
  EXPECT_FALSE(s.blocks[1].modelled);
  EXPECT_EQ(s.blocks[1].kb_id, "obj2");
  EXPECT_TRUE(s.extra.empty());
}

TEST(EpisodeScore, SightingsTellSegmentsFromRecognitionsAndRightOnesFromWrong) {
  const std::vector<PlacedObject> truth = {placed("a", "cube_red", 0.0),
                                           placed("b", "cube_blue", 0.2)};
  kb::Segment segment;
  segment.centroid = Eigen::Vector3d(0.0, 0, 0.02);
  segment.extents = Eigen::Vector3d(0.05, 0.05, 0.05);
  kb::Recognition wrong;
  wrong.type = "cube";
  wrong.color = "red";  // at b, which is blue
  wrong.size = "small";
  wrong.position = Eigen::Vector3d(0.21, 0, 0.025);
  const std::vector<kb::Observation> frame = {{0.0, segment}, {0.0, wrong}};
  const std::vector<BlockSightings> seen = sightings(truth, kModels, frame);
  EXPECT_TRUE(seen[0].in_segment);
  EXPECT_FALSE(seen[0].recognised);
  EXPECT_FALSE(seen[1].in_segment);
  EXPECT_TRUE(seen[1].recognised);
  EXPECT_FALSE(seen[1].recognised_right);
}

}  // namespace
}  // namespace scenekb::perception
