// On real mOSD captures, the segments of one frame, run through the real rule file
// (rules/tabletop.yaml) with the fitted plane as the table, give the scene's on and onTable
// relations. The expected relations were read off each capture's labels and picture
// (docs/perception.md): objects are the labels' numbers, and a segment stands for the object
// most of its points belong to.
//
// Two sets, kept apart: the segmenter's defaults were chosen on the tuning captures (test0,
// test12, test45), and only then run on the captures of stacks the issue names, which are
// the reported ones. test22 and test24 (a box whose middle an object lying across it hides,
// seen as two pieces) were fixed by the hidden-middle join, designed on synthetic scenes
// (segmentation_test) and then loosened once after test24 (docs/perception-validation.md).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <utility>

#include "eval/label_score.h"
#include "eval/segment_relations.h"
#include "mosd_test_support.h"
#include "scenekb/perception/pcd.h"

namespace scenekb::perception {
namespace {

struct Scene {
  const char* file;
  std::set<std::pair<int, int>> on;  // (upper, lower) objects
  std::set<int> on_table;
};

void PrintTo(const Scene& s, std::ostream* os) { *os << s.file; }

// The object each segment mostly covers (label / 10), from the labels.
std::map<int, int> object_of_segments(const Segmentation& s,
                                      const std::vector<std::uint32_t>& labels) {
  std::map<int, int> out;
  for (const FoundSegment& f : s.segments) {
    std::map<int, long> count;
    for (int i : f.indices) ++count[static_cast<int>(labels[i] / 10)];
    int best = 0;
    long most = 0;
    for (auto [object, n] : count)
      if (n > most) most = n, best = object;
    out[f.id] = best;
  }
  return out;
}

class MosdStack : public ::testing::TestWithParam<Scene> {};

TEST_P(MosdStack, SegmentsThroughTheRuleFileGiveOneObjectEachAndTheStacksOnAndOnTable) {
  const auto data = testing::shared_data();
  if (!data) GTEST_SKIP() << testing::kNoDataMessage;
  const Scene& scene = GetParam();
  const LabelledFrame input = read_pcd((*data / "mOSD" / scene.file).string());
  const Segmentation segmentation = segment_tabletop(input.frame);
  ASSERT_TRUE(segmentation.table.has_value());

  kb::WorldModel model(SCENEKB_TABLETOP_RULES);
  const std::vector<SegmentRelation> relations = relate_segments(segmentation, model);
  const std::map<int, int> object = object_of_segments(segmentation, input.labels);

  // One KB object a labelled object: no piece of one (split by occlusion) or fragment is an
  // object of its own.
  std::map<int, int> objects_of;  // labelled object -> KB objects made of its segments
  for (const kb::ObjectState& o : model.objects())
    for (const FoundSegment& f : segmentation.segments)
      if ((f.segment.centroid - o.position).norm() < 1e-6) ++objects_of[object.at(f.id)];
  for (const auto& [labelled, n] : objects_of) EXPECT_EQ(n, 1) << "object " << labelled;

  std::set<std::pair<int, int>> on;
  std::set<int> on_table;
  for (const SegmentRelation& r : relations) {
    if (r.name == "on") {
      const int upper = object.at(r.segments[0]), lower = object.at(r.segments[1]);
      // Two pieces of one object (split by occlusion) touching are not a relation of the scene.
      if (upper != lower) on.insert({upper, lower});
    }
    if (r.name == "onTable") on_table.insert(object.at(r.segments[0]));
  }
  EXPECT_EQ(on, scene.on);
  EXPECT_EQ(on_table, scene.on_table);
}

std::string scene_name(const ::testing::TestParamInfo<Scene>& info) {
  std::string name = info.param.file;
  name = name.substr(name.find('/') + 1);
  return name.substr(0, name.find('.'));
}

INSTANTIATE_TEST_SUITE_P(
    TuningCaptures, MosdStack,
    ::testing::Values(Scene{"test/test0.pcd", {}, {2, 3}}, Scene{"test/test12.pcd", {}, {2, 3, 4}},
                      Scene{"test/test45.pcd", {{4, 2}, {8, 7}}, {2, 3, 5, 6, 7}}),
    scene_name);

INSTANTIATE_TEST_SUITE_P(ReportedCaptures, MosdStack,
                         ::testing::Values(Scene{"test/test16.pcd", {{3, 2}, {4, 3}}, {2}},
                                           Scene{"test/test18.pcd", {{3, 2}}, {2}},
                                           Scene{"test/test19.pcd", {{3, 2}}, {2}},
                                           Scene{"test/test20.pcd", {{3, 2}}, {2}},
                                           Scene{"test/test21.pcd", {{3, 2}, {4, 2}}, {2}},
                                           Scene{"test/test22.pcd", {{3, 2}, {2, 4}}, {4}},
                                           Scene{"test/test24.pcd", {{2, 3}}, {3}},
                                           Scene{"learn/learn20.pcd", {{3, 2}}, {2}},
                                           Scene{"test/test31.pcd", {{4, 2}}, {2, 3}},
                                           Scene{"test/test40.pcd", {{4, 3}}, {2, 3}}),
                         scene_name);

}  // namespace
}  // namespace scenekb::perception
