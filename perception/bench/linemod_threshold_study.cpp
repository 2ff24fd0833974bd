// The paper's threshold effect, on rendered tabletops: LINE-MOD at 95% similarity misses
// blocks that touch others, and lowering the threshold to 85% brings false positives.
// Renders scenes of blocks alone and of blocks in contact (side by side, stacked), runs
// LINE-MOD and LINE-MOD&HS once, and prints precision and recall per threshold: detections
// are scored by their boxes (IoU >= 0.5 with the object's projected box, detection_score.h).
// LINE-MOD is right when it names the shape, LINE-MOD&HS when it names shape and colour.
//
// Usage: linemod_threshold_study [--scenes N] [--first-seed S]. Nothing here is tuned: the
// recognizer's options are its defaults, and the scenes are drawn from the seeds given.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "eval/detection_score.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/synthetic_camera.h"
#include "study_options.h"

namespace sp = scenekb::perception;

namespace {

sp::ObjectModel model(const std::string& type, const std::string& color, sp::Rgb rgb,
                      sp::TriangleMesh mesh, const Eigen::Vector3d& extents) {
  sp::ObjectModel m;
  m.name = type + "_" + color;
  m.type = type;
  m.color = color;
  m.size = "small";
  m.shape = type == "cylinder" ? "cylinder" : "box";
  m.mesh = std::make_shared<const sp::TriangleMesh>(std::move(mesh));
  m.rgb = rgb;
  m.extents = extents;
  return m;
}

std::vector<sp::ObjectModel> block_models() {
  return {
      model("cube", "red", {200, 30, 30}, sp::make_box({0.05, 0.05, 0.05}), {0.05, 0.05, 0.05}),
      model("cube", "green", {30, 170, 40}, sp::make_box({0.05, 0.05, 0.05}), {0.05, 0.05, 0.05}),
      model("cuboid", "blue", {40, 60, 200}, sp::make_box({0.1, 0.05, 0.05}), {0.1, 0.05, 0.05}),
      model("cylinder", "yellow", {220, 200, 40}, sp::make_cylinder(0.025, 0.06),
            {0.05, 0.05, 0.06})};
}

struct Placed {
  std::size_t model = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool in_contact = false;
};

Eigen::Isometry3d at(double x, double y, double z, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

// Even seeds: four objects at least 12 cm apart. Odd seeds: a pair side by side (touching,
// gap up to 2 mm), a stack of two, and one object alone.
std::vector<Placed> draw_scene(const std::vector<sp::ObjectModel>& models, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-0.12, 0.12), y(-0.18, 0.18), yaw(0, 3.14159),
      gap(0, 0.002), jitter(-0.006, 0.006);
  std::uniform_int_distribution<std::size_t> any(0, models.size() - 1), cube(0, 1);
  std::vector<Placed> placed;
  auto far_enough = [&](double px, double py, double min) {
    for (const Placed& p : placed)
      if ((p.pose.translation().head<2>() - Eigen::Vector2d(px, py)).norm() < min) return false;
    return true;
  };
  auto half_height = [&](std::size_t m) { return models[m].extents.z() / 2; };
  if (seed % 2 == 0) {
    while (placed.size() < 4) {
      const double px = x(rng), py = y(rng);
      if (!far_enough(px, py, 0.12)) continue;
      const std::size_t m = any(rng);
      placed.push_back({m, at(px, py, half_height(m), yaw(rng)), false});
    }
    return placed;
  }
  // The pair: two cubes, the second beside the first along the first's x axis.
  const double a = yaw(rng), px = x(rng) * 0.5, py = -0.1 + jitter(rng);
  const std::size_t first = cube(rng), second = cube(rng);
  placed.push_back({first, at(px, py, 0.025, a), true});
  const double step = 0.05 + gap(rng);
  placed.push_back(
      {second, at(px + step * std::cos(a), py + step * std::sin(a), 0.025, a + jitter(rng)), true});
  // The stack: a cube or the cuboid below, a cube or the cylinder on top.
  const std::size_t below = rng() % 2 == 0 ? cube(rng) : 2, above = rng() % 2 == 0 ? cube(rng) : 3;
  const double sx = x(rng) * 0.5, sy = 0.1 + jitter(rng), sa = yaw(rng);
  placed.push_back({below, at(sx, sy, half_height(below), sa), true});
  placed.push_back({above,
                    at(sx + jitter(rng), sy + jitter(rng),
                       2 * half_height(below) + half_height(above), sa + jitter(rng)),
                    true});
  for (;;) {
    const double ox = x(rng), oy = y(rng);
    if (!far_enough(ox, oy, 0.14)) continue;
    const std::size_t m = any(rng);
    placed.push_back({m, at(ox, oy, half_height(m), yaw(rng)), false});
    break;
  }
  return placed;
}

// Plain LINE-MOD names a shape: the red and the green cube models matching one place are
// one detection of a cube, the surer one.
std::vector<sp::LabelledBox> one_per_place(std::vector<sp::LabelledBox> boxes) {
  std::stable_sort(boxes.begin(), boxes.end(),
                   [](const auto& a, const auto& b) { return a.score > b.score; });
  std::vector<sp::LabelledBox> kept;
  for (const sp::LabelledBox& b : boxes) {
    const bool seen = std::any_of(kept.begin(), kept.end(), [&](const sp::LabelledBox& k) {
      return k.label == b.label && sp::intersection_over_union(k.box, b.box) > 0.3;
    });
    if (!seen) kept.push_back(b);
  }
  return kept;
}

struct Tally {
  sp::DetectionScore all;
  int alone_found = 0, alone = 0, contact_found = 0, contact = 0;
  void add(const sp::DetectionScore& s, const std::vector<Placed>& placed) {
    all.true_positives += s.true_positives;
    all.false_positives += s.false_positives;
    all.missed += s.missed;
    for (std::size_t k = 0; k < placed.size(); ++k) {
      (placed[k].in_contact ? contact : alone) += 1;
      if (s.found[k]) (placed[k].in_contact ? contact_found : alone_found) += 1;
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  int scenes = 40;
  std::uint64_t first_seed = 1000;
  CLI::App app("LINE-MOD and LINE-MOD&HS precision and recall per threshold");
  app.add_option("--scenes", scenes, "how many seeds")
      ->transform(scenekb::perception::bench::decimal());
  app.add_option("--first-seed", first_seed, "the first seed")
      ->transform(scenekb::perception::bench::decimal());
  CLI11_PARSE(app, argc, argv);
  const std::vector<sp::ObjectModel> models = block_models();
  const sp::LinemodRecognizer recognizer(models);
  std::printf("trained %d templates of %zu models\n", recognizer.templates(), models.size());

  const std::vector<double> thresholds{0.80, 0.85, 0.90, 0.95};
  std::map<double, Tally> linemod, linemod_hs;
  sp::SyntheticCamera camera;
  sp::RenderedFrame frame;
  const scenekb::kb::CameraPose head = sp::Head{}.camera_pose();
  for (int s = 0; s < scenes; ++s) {
    const std::vector<Placed> placed =
        draw_scene(models, first_seed + static_cast<std::uint64_t>(s));
    sp::TabletopScene scene;
    for (std::size_t k = 0; k < placed.size(); ++k) {
      const sp::ObjectModel& m = models[placed[k].model];
      scene.objects.push_back({static_cast<int>(k) + 1, m.mesh, placed[k].pose, m.rgb});
    }
    camera.render(scene, head, frame);
    std::vector<sp::LabelledBox> by_type, by_name;
    for (const Placed& p : placed) {
      const sp::ObjectModel& m = models[p.model];
      const sp::ImageBox box = sp::projected_box(
          *m.mesh, frame.camera.world_from_camera().inverse() * p.pose, camera.intrinsics());
      by_type.push_back({m.type, box, 0});
      by_name.push_back({m.name, box, 0});
    }
    const std::vector<sp::Detection> found = recognizer.detect(frame.frame, thresholds.front());
    const std::vector<sp::Detection> hs = recognizer.accept_by_hs(frame.frame, found);
    for (double threshold : thresholds) {
      std::vector<sp::LabelledBox> types, names;
      for (const sp::Detection& d : found)
        if (d.similarity >= threshold)
          types.push_back({recognizer.model(d.model).type,
                           {static_cast<double>(d.x), static_cast<double>(d.y),
                            static_cast<double>(d.width), static_cast<double>(d.height)},
                           d.similarity});
      for (const sp::Detection& d : hs)
        if (d.similarity >= threshold)
          names.push_back({d.model,
                           {static_cast<double>(d.x), static_cast<double>(d.y),
                            static_cast<double>(d.width), static_cast<double>(d.height)},
                           d.similarity});
      linemod[threshold].add(sp::score_detections(one_per_place(types), by_type), placed);
      linemod_hs[threshold].add(sp::score_detections(names, by_name), placed);
    }
  }
  std::printf("%d scenes from seed %llu\n", scenes, static_cast<unsigned long long>(first_seed));
  std::printf("%-11s %9s %6s %6s %9s %13s %15s\n", "source", "threshold", "TP", "FP", "precision",
              "recall alone", "recall contact");
  for (const auto& [name, table] :
       {std::pair{"linemod", &linemod}, std::pair{"linemod_hs", &linemod_hs}})
    for (const auto& [threshold, t] : *table)
      std::printf("%-11s %9.2f %6d %6d %9.3f %6.3f (%3d) %8.3f (%3d)\n", name, threshold,
                  t.all.true_positives, t.all.false_positives, t.all.precision(),
                  t.alone == 0 ? 0.0 : static_cast<double>(t.alone_found) / t.alone, t.alone,
                  t.contact == 0 ? 0.0 : static_cast<double>(t.contact_found) / t.contact,
                  t.contact);
  return 0;
}
