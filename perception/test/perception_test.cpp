// The perception runner on rendered tabletops: each source runs at its own rate, its
// observations come in the order the world model takes them and in the world frame, the
// recognitions' poses are refined with the depth, and a tower seen through the runner and the
// real rule file gives `on`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "block_models.h"
#include "eval/segment_relations.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/linemod_source.h"
#include "scenekb/perception/perception.h"
#include "scenekb/perception/segmentation_source.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb::perception {
namespace {

constexpr double kEdge = 0.05;  // testing::cube's

using testing::cube;

constexpr Rgb kRed{200, 30, 30}, kGreen{30, 180, 30};

// The sparse training views below find a block at 85%, not at the paper's 95%.
PerceptionOptions with_threshold(PerceptionOptions o = {}) {
  o.threshold = 0.85;
  return o;
}

std::shared_ptr<const LinemodRecognizer> recognizer() {
  static const auto kTrained = std::make_shared<const LinemodRecognizer>(
      std::vector<ObjectModel>{cube("red", kRed), cube("green", kGreen)}, testing::quick_views());
  return kTrained;
}

Eigen::Isometry3d block_at(const Eigen::Vector3d& where, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = where;
  pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return pose;
}

RenderedFrame render(const std::vector<std::pair<Eigen::Isometry3d, Rgb>>& blocks) {
  TabletopScene scene;
  for (std::size_t k = 0; k < blocks.size(); ++k)
    scene.objects.push_back(
        {static_cast<int>(k) + 1, cube("red", kRed).mesh, blocks[k].first, blocks[k].second});
  SyntheticCamera camera;
  return camera.render(scene, Head{}.camera_pose());
}

bool segmented(const FrameResult& r) { return r.did_run(SegmentationSource::kName); }
bool matched(const FrameResult& r) {
  return r.did_run(LinemodSource::kHsName) || r.did_run(LinemodSource::kPlainName);
}
const std::vector<Detection>& hs(const FrameResult& r) {
  return r.detections_of(LinemodSource::kHsName);
}
const std::vector<Detection>& plain(const FrameResult& r) {
  return r.detections_of(LinemodSource::kPlainName);
}

template <typename T>
std::vector<T> all_of_kind(const std::vector<kb::Observation>& observations) {
  std::vector<T> found;
  for (const kb::Observation& o : observations)
    if (const T* x = std::get_if<T>(&o.what)) found.push_back(*x);
  return found;
}

TEST(PerceptionRunner, EachSourceRunsAtItsOwnRate) {
  const RenderedFrame f = render({{block_at({0.02, 0.03, kEdge / 2}, 0.3), kRed}});
  PerceptionOptions options;
  options.linemod_hs.period_s = 0.3;  // segmentation every frame
  Perception perception(options, recognizer());
  std::vector<double> segmented_at, matched_at;
  for (int k = 0; k <= 6; ++k) {
    const double t = 0.1 * k;
    const FrameResult r = perception.process(f.frame, f.camera, t);
    if (segmented(r)) segmented_at.push_back(t);
    if (matched(r)) matched_at.push_back(t);
  }
  EXPECT_EQ(segmented_at.size(), 7U);
  EXPECT_THAT(matched_at, ::testing::ElementsAre(::testing::DoubleNear(0.0, 1e-12),
                                                 ::testing::DoubleNear(0.3, 1e-12),
                                                 ::testing::DoubleNear(0.6, 1e-12)));
}

// Segmentation on even frames, LINE-MOD&HS on odd ones: on one core no frame pays for both.
// The start counts from the runner's first frame, whatever its clock reads.
TEST(PerceptionRunner, SourcesStartedHalfAPeriodApartTakeTurns) {
  const RenderedFrame f = render({{block_at({0.02, 0.03, kEdge / 2}, 0.3), kRed}});
  PerceptionOptions options = with_threshold();
  options.segmentation.period_s = options.linemod_hs.period_s = 0.2;
  options.linemod_hs.start_after_s = 0.1;
  Perception perception(options, recognizer());
  std::vector<int> segmented_at, matched_at;
  for (int k = 0; k <= 6; ++k) {
    const FrameResult r = perception.process(f.frame, f.camera, 1000.0 + 0.1 * k);
    if (segmented(r)) segmented_at.push_back(k);
    if (matched(r)) matched_at.push_back(k);
    EXPECT_FALSE(r.observations.empty()) << "frame " << k;
  }
  EXPECT_THAT(segmented_at, ::testing::ElementsAre(0, 2, 4, 6));
  EXPECT_THAT(matched_at, ::testing::ElementsAre(1, 3, 5));
}

TEST(PerceptionRunner, AFrameNoSourceIsDueForGivesNoObservationsNotEvenATick) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  PerceptionOptions options;
  options.segmentation.period_s = 1.0;
  options.linemod_hs.enabled = false;
  options.segment_classifier.enabled = false;
  Perception perception(options);
  EXPECT_FALSE(perception.process(f.frame, f.camera, 0.0).observations.empty());
  const FrameResult r = perception.process(f.frame, f.camera, 0.5);
  EXPECT_FALSE(segmented(r));
  EXPECT_TRUE(r.observations.empty());
}

TEST(PerceptionRunner, ObservationsComeAsCameraRecognitionsSegmentsThenTick) {
  const RenderedFrame f = render({{block_at({0.02, 0.03, kEdge / 2}, 0.3), kRed}});
  Perception perception(with_threshold(), recognizer());
  const std::vector<kb::Observation> o = perception.process(f.frame, f.camera, 2.0).observations;
  ASSERT_GE(o.size(), 4U);
  EXPECT_TRUE(std::holds_alternative<kb::CameraPose>(o.front().what));
  EXPECT_TRUE(std::holds_alternative<kb::Tick>(o.back().what));
  // Ranks of the kinds must not decrease along the list.
  int last = 0;
  for (const kb::Observation& x : o) {
    EXPECT_EQ(x.t, 2.0);
    const int rank = static_cast<int>(x.what.index());  // CameraPose, Recognition, Segment, Tick
    EXPECT_GE(rank, last);
    last = rank;
  }
  EXPECT_EQ(all_of_kind<kb::Recognition>(o).size(), 1U);
  EXPECT_EQ(all_of_kind<kb::Segment>(o).size(), 1U);
}

TEST(PerceptionRunner, SegmentsAndRecognitionsAreInTheCallersWorldFrame) {
  const Eigen::Vector3d truth(0.02, 0.03, kEdge / 2);
  const RenderedFrame f = render({{block_at(truth, 0.3), kRed}});
  Perception perception(with_threshold(), recognizer());
  const std::vector<kb::Observation> o = perception.process(f.frame, f.camera, 0.0).observations;
  const auto segments = all_of_kind<kb::Segment>(o);
  ASSERT_EQ(segments.size(), 1U);
  EXPECT_LT((segments[0].centroid - truth).norm(), 0.01) << segments[0].centroid.transpose();
  const auto recognitions = all_of_kind<kb::Recognition>(o);
  ASSERT_EQ(recognitions.size(), 1U);
  EXPECT_EQ(recognitions[0].color, "red");
  // Refined against the depth: millimetres, where the template's pose alone is within 3 cm.
  EXPECT_LT((recognitions[0].position - truth).norm(), 0.005)
      << recognitions[0].position.transpose();
}

TEST(PerceptionRunner, WithoutACameraPoseTheFittedTableIsTheWorldFrame) {
  const RenderedFrame f = render({{block_at({0.1, -0.05, kEdge / 2}, 0.0), kGreen}});
  Perception perception(with_threshold(), recognizer());
  const FrameResult r = perception.process(f.frame, std::nullopt, 0.0);
  ASSERT_TRUE(r.table.has_value());
  const auto cameras = all_of_kind<kb::CameraPose>(r.observations);
  ASSERT_EQ(cameras.size(), 1U);
  EXPECT_TRUE(cameras[0].position.isApprox(r.table->camera_pose.position));
  // The table frame's origin is not the world's, but heights above the table are the same.
  const auto segments = all_of_kind<kb::Segment>(r.observations);
  ASSERT_EQ(segments.size(), 1U);
  EXPECT_NEAR(segments[0].centroid.z(), kEdge / 2, 0.006);
  EXPECT_NEAR(cameras[0].position.z(), f.camera.position.z(), 0.01);
}

TEST(PerceptionRunner, HueAndSaturationKeepTheGreenModelOffARedBlock) {
  const RenderedFrame f = render({{block_at({0.02, 0.03, kEdge / 2}, 0.3), kRed}});
  PerceptionOptions options;
  options.linemod.enabled = true;  // both sources, one matching
  Perception perception(with_threshold(options), recognizer());
  const FrameResult r = perception.process(f.frame, f.camera, 0.0);
  ASSERT_FALSE(hs(r).empty());
  for (const Detection& d : hs(r)) EXPECT_EQ(d.model, "cube_red");
  EXPECT_GE(plain(r).size(), hs(r).size());
}

// On a row of touching blocks (red, green, red), LINE-MOD&HS's matches can straddle two and
// name a neighbour's colour (at 0.8, red matches halfway onto the green block); the segment
// gate drops them. (Blocks of one colour that touch make one segment, whose box the gate
// cannot part: the gate then tests only that the match lies in it.)
TEST(PerceptionRunner, TheSegmentGateDropsRecognitionsOfANeighboursColour) {
  const std::vector<std::pair<Eigen::Vector3d, std::string>> blocks = {
      {{0.0, -0.051, kEdge / 2}, "red"},
      {{0.0, 0.0, kEdge / 2}, "green"},
      {{0.0, 0.051, kEdge / 2}, "red"}};
  std::vector<std::pair<Eigen::Isometry3d, Rgb>> placed;
  placed.reserve(blocks.size());
  for (const auto& [at, color] : blocks)
    placed.push_back({block_at(at, 0.0), color == "red" ? kRed : kGreen});
  const RenderedFrame f = render(placed);
  PerceptionOptions gated = with_threshold();
  gated.threshold = 0.8;
  PerceptionOptions open = gated;
  open.segment_gate = false;
  // Recognitions whose nearest block is of another colour.
  const auto wrong = [&](const PerceptionOptions& options) {
    const FrameResult r = Perception(options, recognizer()).process(f.frame, f.camera, 0.0);
    int n = 0;
    for (const kb::Recognition& g : all_of_kind<kb::Recognition>(r.observations)) {
      const auto nearest = std::min_element(blocks.begin(), blocks.end(), [&](auto& a, auto& b) {
        return (a.first - g.position).norm() < (b.first - g.position).norm();
      });
      n += g.color != nearest->second ? 1 : 0;
    }
    return n;
  };
  const int without = wrong(open);
  ASSERT_GT(without, 0);  // the scene shows the problem
  EXPECT_EQ(wrong(gated), 0);
}

// A segment planted where the test says, red, of the given extents (table frame).
class PlantedSegment : public Source {
 public:
  PlantedSegment(Eigen::Vector3d centre, Eigen::Vector3d extents)
      : centre_(std::move(centre)), extents_(std::move(extents)) {}
  [[nodiscard]] std::string name() const override { return "planted_segment"; }
  std::vector<kb::Observation> observe(FrameContext& context) override {
    const Eigen::Isometry3d table_from_world =
        context.table()->table_from_camera * context.world_from_camera().inverse();
    FoundSegment f;
    f.segment.centroid = table_from_world * centre_;
    f.segment.orientation = Eigen::Quaterniond(table_from_world.linear());
    f.segment.extents = extents_;
    f.segment.points = 1000;
    f.segment.hsv = Eigen::Vector3d(0, 0.85, 0.78);  // red
    context.add_segments({f});
    return {};
  }

 private:
  Eigen::Vector3d centre_, extents_;
};

// The red block's recognitions LINE-MOD&HS keeps with a planted segment the only one of
// the frame (there are no pixels to search around it).
std::size_t gated_recognitions(const RenderedFrame& f, LinemodSourceOptions hs,
                               const Eigen::Vector3d& centre, const Eigen::Vector3d& extents) {
  hs.recognize_around_segments = false;
  Perception p;
  p.add(std::make_unique<PlantedSegment>(centre, extents));
  p.add(std::make_unique<LinemodSource>(recognizer(), hs));
  return all_of_kind<kb::Recognition>(p.process(f.frame, f.camera, 0.0).observations).size();
}

// A segment that took in a sliver of its neighbour is wider than its block, and a match on the
// neighbour can have its centre in it. The gate asks for most of the model's footprint over
// the segment's: here a segment reported 1.6 cm off the block holds the match's centre, is
// of its size and hue, but shares only 68 % of its footprint.
TEST(PerceptionRunner, TheSegmentGateDropsAMatchMostlyOutsideEverySegment) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  const Eigen::Vector3d off(0.0, 0.016, kEdge / 2), cube(kEdge, kEdge, kEdge);
  LinemodSourceOptions hs = with_threshold().linemod_source(true);
  hs.segment_overlap = 0.0;
  EXPECT_EQ(gated_recognitions(f, hs, off, cube), 1U);  // the centre, size and hue tests keep it
  hs.segment_overlap = LinemodSourceOptions{}.segment_overlap;
  EXPECT_EQ(gated_recognitions(f, hs, off, cube), 0U);
}

// LINE-MOD cannot tell a small cube near the camera from a large one farther away: on a
// large block's top, a small block's match of its colour passes every footprint test. A
// segment taller than the model by more than the margin is not the model's.
TEST(PerceptionRunner, TheSegmentGateDropsAModelShorterThanTheSegment) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  const LinemodSourceOptions hs = with_threshold().linemod_source(true);
  const auto with_height = [&](double h) {
    return gated_recognitions(f, hs, {0.0, 0.0, h / 2}, {kEdge, kEdge, h});
  };
  EXPECT_EQ(with_height(kEdge), 1U);
  EXPECT_EQ(with_height(kEdge + 0.9 * hs.segment_margin), 1U);
  EXPECT_EQ(with_height(kEdge - 0.02), 1U);  // a block seen over another keeps its top only
  EXPECT_EQ(with_height(kEdge + 0.02), 0U);  // a 7 cm block's segment
}

// A pose tilted off a face is stood back on it, its turn about the vertical kept.
TEST(PerceptionRunner, ATiltedRecognitionIsStoodUprightOnTheFaceNearestTheTable) {
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond tilted = yaw * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY());
  const Eigen::Matrix3d up = standing_upright(tilted).toRotationMatrix();
  EXPECT_NEAR(up(2, 2), 1.0, 1e-9);  // the model's z is the world's again
  EXPECT_NEAR(std::atan2(up(1, 0), up(0, 0)), 0.4, 1e-9);
  // On its side (its y axis down), slightly tilted: its y axis is vertical again.
  const Eigen::Quaterniond side =
      yaw * Eigen::AngleAxisd(-std::numbers::pi / 2 + 0.1, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(standing_upright(side).toRotationMatrix()(2, 1), -1.0, 1e-9);
  // Upright already: unchanged.
  EXPECT_TRUE(standing_upright(yaw).isApprox(yaw, 1e-12));
}

// Searching only around the segments finds the blocks that searching the whole image finds.
TEST(PerceptionRunner, RecognitionAroundTheSegmentsFindsTheBlocksTheWholeImageDoes) {
  const RenderedFrame f = render({{block_at({0.02, 0.03, kEdge / 2}, 0.3), kRed},
                                  {block_at({-0.12, 0.1, kEdge / 2}, 0.9), kGreen}});
  PerceptionOptions around = with_threshold();
  PerceptionOptions whole = around;
  whole.recognize_around_segments = false;
  const FrameResult a = Perception(around, recognizer()).process(f.frame, f.camera, 0.0);
  const FrameResult w = Perception(whole, recognizer()).process(f.frame, f.camera, 0.0);
  ASSERT_EQ(a.segments.size(), 2U);
  ASSERT_FALSE(hs(w).empty());
  auto matches = [](const std::vector<Detection>& found) {
    std::multiset<std::tuple<std::string, int, int, int>> m;
    for (const Detection& d : found) m.insert({d.model, d.template_id, d.x, d.y});
    return m;
  };
  EXPECT_EQ(matches(hs(a)), matches(hs(w)));
}

// A block on a small table, and one held beside it, off its outline (and off its plane,
// whose inliers would widen the outline). LINE-MOD over the whole image finds both; the
// search around the segments finds the one on the table, as the whole image does, and not
// the held one: on a frame where segmentation is not due too (the quick segmentation
// bounds the search there).
TEST(PerceptionRunner, OnAFrameWithoutSegmentationRecognitionSearchesAroundAQuickSegmentation) {
  TabletopScene scene;
  scene.table_size = Eigen::Vector2d(0.3, 0.3);
  scene.objects.push_back({1, cube("red", kRed).mesh, block_at({0.0, 0.0, kEdge / 2}, 0.3), kRed});
  scene.objects.push_back({2, cube("red", kRed).mesh, block_at({0.0, 0.3, 0.1}, 0.3), kRed});
  SyntheticCamera camera;
  const RenderedFrame f = camera.render(scene, Head{}.camera_pose());
  PerceptionOptions around = with_threshold();
  around.segmentation.period_s = 10;  // at 0 only; LINE-MOD&HS on every frame
  around.segment_gate = false;        // the held block is no segment: keep what is found
  PerceptionOptions whole = around;
  whole.recognize_around_segments = false;
  Perception a(around, recognizer()), w(whole, recognizer());
  auto matches = [](const std::vector<Detection>& found) {
    std::set<std::tuple<std::string, int, int, int>> m;
    for (const Detection& d : found) m.insert({d.model, d.template_id, d.x, d.y});
    return m;
  };
  for (double t : {0.0, 0.1}) {
    SCOPED_TRACE("at t = " + std::to_string(t));
    const FrameResult ra = a.process(f.frame, f.camera, t);
    const FrameResult rw = w.process(f.frame, f.camera, t);
    EXPECT_EQ(segmented(ra), t == 0.0);
    EXPECT_EQ(ra.segments.size(), t == 0.0 ? 1U : 0U);  // the held block is no segment
    ASSERT_TRUE(matched(ra));
    const auto in_region = matches(hs(ra)), everywhere = matches(hs(rw));
    EXPECT_FALSE(in_region.empty());
    EXPECT_TRUE(
        std::includes(everywhere.begin(), everywhere.end(), in_region.begin(), in_region.end()));
    // What the whole image finds beyond the region is on the held block, left of the
    // other in the image (the camera looks along +x, so +y is to its left).
    int beyond = 0;
    for (const Detection& d : hs(rw))
      if (!in_region.contains({d.model, d.template_id, d.x, d.y})) {
        ++beyond;
        for (const Detection& r : hs(ra)) EXPECT_LT(d.x + d.width, r.x);
      }
    EXPECT_GT(beyond, 0);
  }
}

// A table with nothing on it: no segment, so nothing to search; the recognizers have run
// (and are not due on the next frame).
TEST(PerceptionRunner, AroundNoSegmentRecognitionFindsNothingAndCountsAsRun) {
  const RenderedFrame f = render({});
  PerceptionOptions options = with_threshold();
  options.linemod_hs.period_s = 10;
  Perception perception(options, recognizer());
  const FrameResult first = perception.process(f.frame, f.camera, 0.0);
  EXPECT_TRUE(first.segments.empty());
  EXPECT_TRUE(matched(first));
  EXPECT_TRUE(hs(first).empty());
  EXPECT_FALSE(matched(perception.process(f.frame, f.camera, 0.1)));
}

TEST(PerceptionRunner, ATowerSeenThroughTheRunnerGivesOnThroughTheRuleFile) {
  // A cube on a larger slab: the step between them is a concave edge, which the convex split
  // parts whatever the colours (FlushStack below has no such edge).
  TabletopScene scene;
  scene.objects.push_back({1, std::make_shared<const TriangleMesh>(make_box({0.1, 0.08, 0.04})),
                           block_at({0.0, 0.0, 0.02}, 0.2), kRed});
  scene.objects.push_back(
      {2, cube("green", kGreen).mesh, block_at({0.004, -0.003, 0.04 + kEdge / 2}, 0.6), kGreen});
  const RenderedFrame f = SyntheticCamera().render(scene, Head{}.camera_pose());
  PerceptionOptions options;
  options.linemod_hs.enabled = false;  // segments alone
  options.segment_classifier.enabled = false;
  Perception perception(options);
  kb::WorldModel model(SCENEKB_TABLETOP_RULES);
  const FrameResult r = perception.process(f.frame, f.camera, 0.0);
  model.observe(r.observations);
  const std::vector<kb::Relation> relations = model.relations();
  const auto named = [&](const char* name) {
    return std::count_if(relations.begin(), relations.end(),
                         [&](const kb::Relation& r) { return r.name == name; });
  };
  EXPECT_EQ(named("on"), 1);
  EXPECT_EQ(named("onTable"), 1);
}

// Segmentation and LINE-MOD&HS once in ten seconds: a source that has run is not due again
// within a test.
Perception once_in_ten_seconds() {
  PerceptionOptions options = with_threshold();
  options.segmentation.period_s = 10;
  options.linemod_hs.period_s = 10;
  options.segment_classifier.period_s = 10;
  return Perception(options, recognizer());
}

TEST(PerceptionRunner, WithoutACameraPoseAFrameWithNoTableRunsNoSourceAndLeavesEachDue) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  Perception perception = once_in_ten_seconds();
  RgbdFrame no_depth = f.frame;
  for (Eigen::Vector3f& p : no_depth.points) p.setConstant(std::nanf(""));
  const FrameResult blind = perception.process(no_depth, std::nullopt, 0.0);
  EXPECT_TRUE(blind.ran.empty());  // no table, so no world frame to place anything in
  EXPECT_TRUE(blind.observations.empty());
  // Neither ran, so both are due on the next frame.
  const FrameResult next = perception.process(f.frame, std::nullopt, 0.1);
  EXPECT_TRUE(segmented(next));
  EXPECT_TRUE(matched(next));
  EXPECT_FALSE(all_of_kind<kb::Recognition>(next.observations).empty());
  EXPECT_EQ(all_of_kind<kb::Segment>(next.observations).size(), 1U);
}

// The runner fits the table for the world frame on every frame a source is due: the same
// table, whether a segmentation, the quick segmentation that bounds LINE-MOD, or nothing
// else (the whole image searched) uses it.
TEST(PerceptionRunner, WithoutACameraPoseTheWorldFrameIsTheSameWhetherOrNotSegmentationIsDue) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  for (const bool around : {true, false}) {
    SCOPED_TRACE(around ? "around the segments" : "the whole image");
    PerceptionOptions options = with_threshold();
    options.segmentation.period_s = 10;  // at 0 only; LINE-MOD&HS on every frame
    options.recognize_around_segments = around;
    Perception perception(options, recognizer());
    const FrameResult full = perception.process(f.frame, std::nullopt, 0.0);
    const FrameResult table_only = perception.process(f.frame, std::nullopt, 0.1);
    ASSERT_TRUE(segmented(full));
    ASSERT_FALSE(segmented(table_only));
    ASSERT_TRUE(full.table.has_value() && table_only.table.has_value());
    EXPECT_EQ(table_only.table->plane, full.table->plane);
    const auto a = all_of_kind<kb::CameraPose>(full.observations);
    const auto b = all_of_kind<kb::CameraPose>(table_only.observations);
    ASSERT_EQ(a.size(), 1U);
    ASSERT_EQ(b.size(), 1U);
    EXPECT_EQ(a[0].position, b[0].position);
    EXPECT_TRUE(a[0].orientation.isApprox(b[0].orientation, 0));
  }
}

// A source of the tests: at each segment an earlier source found, a recognition of a marker
// of its own, placed where the segment is in the world frame. It throws on the frame
// `throw_at`, and refuses a frame without segments.
class MarkerSource : public Source {
 public:
  explicit MarkerSource(std::string name = "markers", std::optional<double> throw_at = {})
      : name_(std::move(name)), throw_at_(throw_at) {}
  [[nodiscard]] std::string name() const override { return name_; }
  std::vector<kb::Observation> observe(FrameContext& frame) override {
    if (throw_at_ && frame.time() == *throw_at_) throw std::runtime_error("a marker reader fault");
    const std::vector<FoundSegment>* segments = frame.segments();
    if (segments == nullptr) throw std::runtime_error("no segmentation before the markers");
    const std::optional<Table>& table = frame.table();
    std::vector<kb::Observation> out;
    std::vector<Detection> boxes;
    for (const FoundSegment& s : *segments) {
      kb::Recognition r;
      r.source = name_;
      r.type = "marker";
      r.color = "yellow";
      r.size = "small";
      r.position =
          frame.world_from_camera() * table->table_from_camera.inverse() * s.segment.centroid;
      r.extents = s.segment.extents;
      r.similarity = 1.0;
      out.push_back({frame.time(), r});
      Detection box;
      box.model = "marker";
      box.similarity = 1.0;
      boxes.push_back(box);
    }
    frame.add_detections(name_, std::move(boxes));
    return out;
  }

 private:
  std::string name_;
  std::optional<double> throw_at_;
};

TEST(PerceptionRunner, ASourceOfTheCallersRunsAfterTheOnesBeforeItAndItsRecognitionsReachTheModel) {
  const RenderedFrame f = render({{block_at({0.02, 0.03, kEdge / 2}, 0.3), kRed},
                                  {block_at({-0.12, 0.1, kEdge / 2}, 0.9), kGreen}});
  PerceptionOptions segments_only;
  segments_only.linemod_hs.enabled = false;
  segments_only.segment_classifier.enabled = false;
  Perception perception(segments_only);
  perception.add(std::make_unique<MarkerSource>());
  EXPECT_THAT(perception.sources(), ::testing::ElementsAre(SegmentationSource::kName, "markers"));
  const FrameResult r = perception.process(f.frame, f.camera, 0.0);
  EXPECT_THAT(r.ran, ::testing::ElementsAre(SegmentationSource::kName, "markers"));
  EXPECT_EQ(r.detections_of("markers").size(), 2U);
  // Its recognitions come before the segments, as every recognition does.
  const auto recognitions = all_of_kind<kb::Recognition>(r.observations);
  ASSERT_EQ(recognitions.size(), 2U);
  EXPECT_EQ(recognitions[0].source, "markers");
  int last = 0;
  for (const kb::Observation& o : r.observations) {
    EXPECT_GE(static_cast<int>(o.what.index()), last);
    last = static_cast<int>(o.what.index());
  }
  kb::WorldModel model(SCENEKB_TABLETOP_RULES);
  model.observe(r.observations);
  const auto objects = model.objects();
  ASSERT_EQ(objects.size(), 2U);  // the segments explain the markers: no unknown object
  for (const kb::ObjectState& o : objects) {
    EXPECT_EQ(o.type, "marker");
    EXPECT_EQ(o.color, "yellow");
  }
}

TEST(PerceptionRunner, SourcesMustHaveNamesOfTheirOwnAndReportOnlyWhatIsTheirs) {
  Perception perception;
  EXPECT_THROW(perception.add(nullptr), std::invalid_argument);
  EXPECT_THROW(perception.add(std::make_unique<MarkerSource>("")), std::invalid_argument);
  perception.add(std::make_unique<MarkerSource>());
  EXPECT_THAT([&] { perception.add(std::make_unique<MarkerSource>()); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("markers")));
  SourceSchedule backwards;
  backwards.period_s = -1;
  EXPECT_THROW(perception.add(std::make_unique<MarkerSource>("other"), backwards),
               std::invalid_argument);

  class Ticking : public Source {
   public:
    [[nodiscard]] std::string name() const override { return "ticking"; }
    std::vector<kb::Observation> observe(FrameContext& frame) override {
      return {{frame.time(), kb::Tick{}}};
    }
  };
  Perception ticking;
  ticking.add(std::make_unique<Ticking>());
  const RenderedFrame f = render({});
  EXPECT_THROW((void)ticking.process(f.frame, f.camera, 0.0), std::logic_error);

  // A source that reports what it is given to: another source's name, a position that is
  // not a number, another time.
  class Reporting : public Source {
   public:
    explicit Reporting(kb::Recognition said, double dt = 0) : said_(std::move(said)), dt_(dt) {}
    [[nodiscard]] std::string name() const override { return "reporting"; }
    std::vector<kb::Observation> observe(FrameContext& frame) override {
      return {{frame.time() + dt_, said_}};
    }

   private:
    kb::Recognition said_;
    double dt_;
  };
  kb::Recognition fine;
  fine.source = "reporting";
  fine.type = "marker";
  fine.similarity = 1.0;
  const auto refusal = [&](kb::Recognition said, double dt, const std::string& why) {
    Perception p;
    p.add(std::make_unique<Reporting>(std::move(said), dt));
    EXPECT_THAT([&] { (void)p.process(f.frame, f.camera, 0.0); },
                ::testing::ThrowsMessage<std::logic_error>(::testing::HasSubstr(why)))
        << why;
  };
  kb::Recognition other = fine;
  other.source = "linemod";
  refusal(other, 0, "source 'linemod'");
  kb::Recognition nowhere = fine;
  nowhere.position.x() = std::numeric_limits<double>::quiet_NaN();
  refusal(nowhere, 0, "cannot take");
  refusal(fine, 1, "on the frame of");
  Perception reporting;
  reporting.add(std::make_unique<Reporting>(fine));
  EXPECT_EQ(
      all_of_kind<kb::Recognition>(reporting.process(f.frame, f.camera, 0.0).observations).size(),
      1U);
}

TEST(PerceptionRunner, AMovedFromRunnerHasNoSources) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  PerceptionOptions segments_only;
  segments_only.linemod_hs.enabled = false;
  segments_only.segment_classifier.enabled = false;
  Perception a(segments_only);
  Perception b = std::move(a);
  EXPECT_FALSE(b.process(f.frame, f.camera, 0.0).observations.empty());
  EXPECT_TRUE(a.sources().empty());  // NOLINT(bugprone-use-after-move): what it does is the test
  EXPECT_TRUE(a.process(f.frame, f.camera, 0.0).observations.empty());  // NOLINT
}

TEST(PerceptionRunner, AFrameThatThrowsLeavesItsSourcesDueForTheNextFrame) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  Perception perception = once_in_ten_seconds();
  perception.add(std::make_unique<MarkerSource>("markers", 0.0), {true, 10});
  EXPECT_THAT([&] { (void)perception.process(f.frame, f.camera, 0.0); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("marker")));
  const FrameResult r = perception.process(f.frame, f.camera, 0.1);
  EXPECT_THAT(r.ran, ::testing::ElementsAre(SegmentationSource::kName, LinemodSource::kHsName,
                                            SegmentClassifier::kName, "markers"));
  EXPECT_EQ(all_of_kind<kb::Segment>(r.observations).size(), 1U);
  // Now that they have run, none is due again within its period.
  EXPECT_TRUE(perception.process(f.frame, f.camera, 0.2).ran.empty());
}

// A frame whose colours do not match its points is refused before any source sees it, and
// leaves them due; without a camera pose too, where the table would be fitted first.
TEST(PerceptionRunner, AMalformedFrameIsRefusedAndLeavesTheSourcesDue) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  PerceptionOptions options = with_threshold();
  options.segmentation.period_s = 10;
  options.linemod_hs.period_s = 0.15;
  Perception perception(options, recognizer());
  ASSERT_TRUE(matched(perception.process(f.frame, std::nullopt, 0.0)));
  RgbdFrame broken = f.frame;
  broken.colors.pop_back();
  EXPECT_THAT([&] { (void)perception.process(broken, std::nullopt, 0.2); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("colours")));
  RgbdFrame too_small = f.frame;
  too_small.width -= 1;  // the declared size no longer the points'
  EXPECT_THAT([&] { (void)perception.process(too_small, f.camera, 0.2); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("points")));
  // Had the frame at 0.2 counted, recognition would not be due again until 0.35.
  const FrameResult r = perception.process(f.frame, std::nullopt, 0.25);
  EXPECT_FALSE(segmented(r));
  EXPECT_TRUE(matched(r));
}

TEST(PerceptionRunner, ABackwardsTimeABadPeriodOrStartOrLinemodWithoutARecognizerAreRefused) {
  const RenderedFrame f = render({{block_at({0.0, 0.0, kEdge / 2}, 0.0), kRed}});
  PerceptionOptions segments_only;
  segments_only.linemod_hs.enabled = false;
  segments_only.segment_classifier.enabled = false;
  Perception perception(segments_only);
  (void)perception.process(f.frame, f.camera, 1.0);
  EXPECT_THROW((void)perception.process(f.frame, f.camera, 0.5), std::invalid_argument);
  EXPECT_THROW(Perception(PerceptionOptions{}), std::invalid_argument);  // linemod_hs is on
  PerceptionOptions bad = segments_only;
  bad.segmentation.period_s = -1;
  EXPECT_THROW(Perception{bad}, std::invalid_argument);
  bad = segments_only;
  bad.segmentation.start_after_s = std::nan("");
  EXPECT_THAT([&] { (void)Perception{bad}; },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("start")));
  bad = segments_only;
  bad.threshold = 1.5;
  EXPECT_THROW(Perception{bad}, std::invalid_argument);
  bad = segments_only;
  bad.recognition_margin_px = -1;
  EXPECT_THROW(Perception{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace scenekb::perception
