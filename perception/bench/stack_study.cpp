// Stacks of boxes on rendered tabletops, segmented and run through rules/tabletop.yaml: how
// often a frame's segments give the stack's `on` and `onTable` relations, and how far the
// segments' bottoms and tops are from the truth. The study the segmenter's box options are
// chosen on (docs/perception.md), so that the real mOSD stacks stay a holdout.
//
// Usage: stack_study [--scenes N] [--first-seed S] [--seed-resolution R]
//                    [--voxel-resolution R] [--concavity DEG] [--color-split DEG]
//                    [--color-importance W] [--tilings 1|2]
//                    [--quantile Q]
//                    [--max-widening F] [--verbose]
// Each seed draws a stack of two or three boxes (random sizes, offsets and turns), one box
// alone, the colours and the head's pan and tilt. With --max-widening F an upper box is at
// most F times as wide (each way) as the one below: stacks of blocks of similar size, whose
// faces are often nearly flush.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/segment_relations.h"
#include "scenekb/kb/geometry.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/mesh.h"
#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/synthetic_camera.h"
#include "study_options.h"

namespace sp = scenekb::perception;

namespace {

struct Box {
  Eigen::Vector3d size;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // centre, world frame
};

struct Stack {
  std::vector<Box> boxes;  // boxes[0] on the table, boxes[k] on boxes[k - 1]; the last alone
  std::size_t stacked = 0;
  sp::Head head;
};

Eigen::Isometry3d at(double x, double y, double z, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

Stack draw(std::uint64_t seed, double max_widening) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> side(0.04, 0.14), height(0.03, 0.15),
      yaw(0, std::numbers::pi), turn(-0.4, 0.4), offset(-0.3, 0.3), unit(0, 1);
  Stack s;
  s.stacked = 2 + static_cast<std::size_t>(rng() % 2);
  const double x = (unit(rng) - 0.5) * 0.2, y = (unit(rng) - 0.5) * 0.2, a = yaw(rng);
  double z = 0;
  for (std::size_t k = 0; k < s.stacked; ++k) {
    Box b;
    b.size = Eigen::Vector3d(side(rng), side(rng), height(rng));
    double bx = x, by = y, ba = a;
    if (k > 0) {
      // On the box below, shifted by up to 30% of its size, turned by up to 0.4 rad.
      const Box& below = s.boxes.back();
      if (max_widening > 0) {
        b.size.x() = std::min(b.size.x(), max_widening * below.size.x());
        b.size.y() = std::min(b.size.y(), max_widening * below.size.y());
      }
      const Eigen::Vector3d shift(offset(rng) * below.size.x(), offset(rng) * below.size.y(), 0);
      const Eigen::Vector3d c = below.pose * Eigen::Vector3d(shift.x(), shift.y(), 0);
      bx = c.x(), by = c.y(), ba = a + turn(rng);
    }
    b.pose = at(bx, by, z + b.size.z() / 2, ba);
    z += b.size.z();
    s.boxes.push_back(b);
  }
  // One box alone, 25 cm to the side.
  Box alone;
  alone.size = Eigen::Vector3d(side(rng), side(rng), height(rng));
  alone.pose = at(x + 0.05, y + (y > 0 ? -0.25 : 0.25), alone.size.z() / 2, yaw(rng));
  s.boxes.push_back(alone);
  s.head.pan_deg = (unit(rng) - 0.5) * 30;
  s.head.tilt_deg = 30 + unit(rng) * 25;
  return s;
}

// rules/tabletop.yaml's view_margin_deg, view_near and view_far.
constexpr double kViewMarginDeg = 5.0, kViewNear = 0.3, kViewFar = 2.0;

struct Tally {
  int scenes = 0, right = 0, on_expected = 0, on_found = 0, on_false = 0, table_wrong = 0,
      unsegmented = 0, wrong_near_border = 0;
  std::vector<double> bottom_error, top_error, gap;
};

void print(const char* label, std::vector<double> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  double mean = 0;
  for (double e : v) mean += e;
  mean /= static_cast<double>(v.size());
  std::printf("  %-28s mean %+.4f  |median| %.4f  |p90| %.4f  |max| %.4f  (n %zu)\n", label, mean,
              std::abs(v[v.size() / 2]), std::abs(v[v.size() * 9 / 10]), std::abs(v.back()),
              v.size());
}

}  // namespace

int run(int argc, char** argv) {
  int scenes = 60;
  std::uint64_t first_seed = 0;
  sp::SegmenterOptions options;
  bool verbose = false;
  double max_widening = 0;  // no bound
  CLI::App app("Stacks of boxes on rendered tabletops, segmented and run through the rules");
  using scenekb::perception::bench::decimal;
  using scenekb::perception::bench::finite;
  // The segmenter checks its own options (an error names the one refused).
  app.add_option("--scenes", scenes, "how many seeds")->transform(decimal());
  app.add_option("--first-seed", first_seed, "the first seed")->transform(decimal());
  app.add_option("--seed-resolution", options.seed_resolution)->check(finite());
  app.add_option("--voxel-resolution", options.voxel_resolution)->check(finite());
  app.add_option("--concavity", options.concavity_tolerance_deg, "degrees")->check(finite());
  app.add_option("--color-importance", options.supervoxel_color_importance)->check(finite());
  app.add_option("--color-split", options.color_split_hue_deg, "degrees")->check(finite());
  int tilings = options.second_tiling ? 2 : 1;
  app.add_option("--tilings", tilings)->check(CLI::Range(1, 2));
  app.add_option("--quantile", options.height_quantile)->check(finite());
  app.add_option("--max-widening", max_widening, "0 for no bound")
      ->check(finite())
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--verbose", verbose, "print each scene");
  CLI11_PARSE(app, argc, argv);
  options.second_tiling = tilings == 2;
  const std::vector<sp::Rgb> palette{{200, 40, 40},  {40, 160, 60},  {50, 70, 200},
                                     {220, 200, 50}, {200, 120, 40}, {150, 60, 170}};
  sp::SyntheticCamera camera;
  sp::RenderedFrame frame;
  Tally t;
  for (int n = 0; n < scenes; ++n) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(n);
    const Stack stack = draw(seed, max_widening);
    sp::TabletopScene scene;
    for (std::size_t k = 0; k < stack.boxes.size(); ++k)
      scene.objects.push_back(
          {static_cast<int>(k) + 1,
           std::make_shared<const sp::TriangleMesh>(sp::make_box(stack.boxes[k].size)),
           stack.boxes[k].pose, palette[(seed + k) % palette.size()]});
    camera.render(scene, stack.head.camera_pose(), frame);
    const sp::Segmentation segmentation = sp::segment_tabletop(frame.frame, options);
    ++t.scenes;
    if (!segmentation.table) {
      ++t.unsegmented;
      continue;
    }
    // The object each segment mostly covers.
    std::map<int, int> object_of;
    std::map<int, const sp::FoundSegment*> segment_of;  // the largest segment of each object
    for (const sp::FoundSegment& f : segmentation.segments) {
      std::map<int, long> count;
      for (int i : f.indices) ++count[frame.object_at[static_cast<std::size_t>(i)]];
      const auto most = std::max_element(count.begin(), count.end(),
                                         [](auto a, auto b) { return a.second < b.second; });
      object_of[f.id] = most->first;
      auto& best = segment_of[most->first];
      if (best == nullptr || best->indices.size() < f.indices.size()) best = &f;
    }
    scenekb::kb::WorldModel model(SCENEKB_TABLETOP_RULES);
    std::set<std::pair<int, int>> on;
    std::set<int> on_table;
    const std::vector<sp::SegmentRelation> relations = sp::relate_segments(segmentation, model);
    for (const sp::SegmentRelation& r : relations) {
      if (r.name == "on") {
        const int a = object_of[r.segments[0]], b = object_of[r.segments[1]];
        if (a != b) on.insert({a, b});
      }
      if (r.name == "onTable") on_table.insert(object_of[r.segments[0]]);
    }
    std::set<std::pair<int, int>> expected_on;
    for (std::size_t k = 1; k < stack.stacked; ++k)
      expected_on.insert({static_cast<int>(k) + 1, static_cast<int>(k)});
    const std::set<int> expected_table{1, static_cast<int>(stack.boxes.size())};
    t.on_expected += static_cast<int>(expected_on.size());
    for (const auto& r : on) (expected_on.contains(r) ? t.on_found : t.on_false) += 1;
    if (on_table != expected_table) ++t.table_wrong;
    // The rule file makes objects only of segments inside its narrowed field of view
    // (view_margin_deg, 5 degrees in rules/tabletop.yaml): a box near the image's border
    // is seen and segmented, and left out of the relations on purpose.
    scenekb::kb::FieldOfView view;
    view.position = segmentation.table->camera_pose.position;
    view.orientation = segmentation.table->camera_pose.orientation;
    view.horizontal_deg =
        segmentation.table->camera_pose.horizontal_fov_deg.value_or(view.horizontal_deg);
    view.vertical_deg =
        segmentation.table->camera_pose.vertical_fov_deg.value_or(view.vertical_deg);
    view.margin_deg = kViewMarginDeg;
    view.near = kViewNear;
    view.far = kViewFar;
    std::set<int> near_border;
    for (const sp::FoundSegment& f : segmentation.segments)
      if (!scenekb::kb::in_view(view, f.segment.centroid)) near_border.insert(f.id);
    const bool right = on == expected_on && on_table == expected_table;
    if (!right && !near_border.empty()) ++t.wrong_near_border;
    if (right) {
      ++t.right;
    } else if (verbose) {
      std::printf("seed %llu: %zu stacked, %zu segments; on", static_cast<unsigned long long>(seed),
                  stack.stacked, segmentation.segments.size());
      for (auto [a, b] : on) std::printf(" (%d,%d)", a, b);
      std::printf("; onTable");
      for (int o : on_table) std::printf(" %d", o);
      std::printf("; segments:");
      for (const sp::FoundSegment& f : segmentation.segments)
        std::printf(" %d->%d [%.3f..%.3f] %zu points%s", f.id, object_of[f.id],
                    f.segment.centroid.z() - f.segment.extents.z() / 2,
                    f.segment.centroid.z() + f.segment.extents.z() / 2, f.indices.size(),
                    near_border.contains(f.id) ? " (near the border)" : "");
      std::printf("; relations:");
      sp::Annotation drawn;
      for (const sp::SegmentRelation& r : relations) {
        std::string text = r.name + "(";
        for (std::size_t k = 0; k < r.segments.size(); ++k)
          text += (k == 0 ? "" : ",") + std::to_string(r.segments[k]);
        text += ")";
        std::printf(" %s", text.c_str());
        drawn.notes.push_back(text);
      }
      std::printf("\n");
      if (std::getenv("STACK_STUDY_DUMP") != nullptr) {
        drawn.segments = segmentation.segments;
        sp::write_annotated("/tmp/stack_" + std::to_string(seed) + ".png", frame.frame, drawn);
      }
    }
    // Heights against the truth (the table frame's z is the world's: the table is z = 0).
    for (std::size_t k = 0; k < stack.boxes.size(); ++k) {
      const auto found = segment_of.find(static_cast<int>(k) + 1);
      if (found == segment_of.end()) continue;
      const scenekb::kb::Segment& g = found->second->segment;
      const double bottom = g.centroid.z() - g.extents.z() / 2,
                   top = g.centroid.z() + g.extents.z() / 2;
      const double true_bottom =
          stack.boxes[k].pose.translation().z() - stack.boxes[k].size.z() / 2;
      if (k > 0 && k < stack.stacked) {
        t.bottom_error.push_back(bottom - true_bottom);
        const auto below = segment_of.find(static_cast<int>(k));
        if (below != segment_of.end())
          t.gap.push_back(bottom - (below->second->segment.centroid.z() +
                                    below->second->segment.extents.z() / 2));
      }
      t.top_error.push_back(top - (true_bottom + stack.boxes[k].size.z()));
    }
  }
  std::printf("%d scenes from seed %llu, seed_resolution %.3f, height_quantile %.3f\n", t.scenes,
              static_cast<unsigned long long>(first_seed), options.seed_resolution,
              options.height_quantile);
  std::printf(
      "  scenes entirely right %d of %d; on found %d of %d, false on %d; onTable wrong "
      "in %d; no table %d\n",
      t.right, t.scenes, t.on_found, t.on_expected, t.on_false, t.table_wrong, t.unsegmented);
  std::printf("  wrong scenes with a segment outside the rule file's narrowed view: %d\n",
              t.wrong_near_border);
  print("bottom of stacked boxes", t.bottom_error);
  print("gap to the box below", t.gap);
  print("top of every box", t.top_error);
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::invalid_argument& e) {  // an option the segmenter refuses
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 2;
  }
}
