// Colour-gradient LINE-MOD on real images: the four RGB frames of LINEMOD-Occluded (BOP
// format) in ../shared/data/bop_lmo, with templates trained from the dataset's own PLY
// models rendered by the synthetic camera. Prints, per threshold, detection precision and
// recall against scene_gt.json (a detection is right when it names the object and its box
// overlaps the object's projected box by IoU >= 0.5), and each object's best match.
// The figures of docs/perception.md. Usage: bop_lmo_report [DATA_DIR]
//
// No depth (the subset has none), so LINE (gradients only); the view sphere is the one
// trained below, chosen from the dataset's documented range (objects at 0.35-1.5 m,
// elevations 0-90 degrees), not fitted to these frames.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "eval/bop.h"
#include "eval/detection_score.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/linemod.h"

namespace sp = scenekb::perception;

namespace {

std::string data_dir(int argc, char** argv) {
  if (argc > 1) return argv[1];
  if (const char* env = std::getenv("SCENEKB_DATA")) return std::string(env) + "/bop_lmo";
  return std::string(SCENEKB_SOURCE_DIR) + "/../shared/data/bop_lmo";
}

sp::ImageBox box_of(const sp::Detection& d) {
  return {static_cast<double>(d.x), static_cast<double>(d.y), static_cast<double>(d.width),
          static_cast<double>(d.height)};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = data_dir(argc, argv);
  if (!std::filesystem::is_directory(root)) {
    std::fprintf(stderr, "bop_lmo_report: no data at %s (give DATA_DIR or set SCENEKB_DATA)\n",
                 root.c_str());
    return 1;
  }
  try {
    const sp::BopScene scene = sp::read_bop_scene(root + "/test/000002");
    if (scene.images.empty()) throw std::runtime_error("no images in " + root);
    const std::map<int, std::string> names{{1, "ape"}, {6, "cat"}, {9, "duck"}};
    std::vector<sp::ObjectModel> models;
    std::map<std::string, std::shared_ptr<const sp::TriangleMesh>> meshes;
    for (const auto& [id, name] : names) {
      sp::ObjectModel m;
      m.name = name;
      m.type = name;
      m.mesh = std::make_shared<const sp::TriangleMesh>(
          sp::load_ply(sp::bop_model_path(root + "/models", id), 0.001));
      meshes[name] = m.mesh;
      models.push_back(std::move(m));
    }
    sp::ViewSphere views;
    views.azimuths = 24;
    views.elevations_deg = {10.0, 25.0, 40.0, 55.0, 70.0, 85.0};
    views.distances_m = {0.9, 1.15};
    sp::RecognizerOptions options;
    options.use_depth = false;
    const auto start = std::chrono::steady_clock::now();
    const sp::LinemodRecognizer recognizer(models, views, scene.images.front().intrinsics, options);
    std::printf("trained %d templates of %zu models in %.0f s\n", recognizer.templates(),
                models.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());

    const std::vector<double> thresholds{0.70, 0.75, 0.80, 0.85, 0.90, 0.95};
    std::map<double, sp::DetectionScore> totals;
    for (const sp::BopImage& image : scene.images) {
      sp::PinholeCamera camera;
      camera.fx = image.intrinsics.fx;
      camera.fy = image.intrinsics.fy;
      camera.principal_point = Eigen::Vector2d(image.intrinsics.cx, image.intrinsics.cy);
      const sp::RgbdFrame frame = sp::read_color_image(image.rgb_path, camera);
      std::vector<sp::LabelledBox> truth;
      for (const sp::BopObject& o : image.objects)
        if (names.count(o.object_id) != 0)
          truth.push_back({names.at(o.object_id),
                           sp::projected_box(*meshes.at(names.at(o.object_id)), o.camera_from_model,
                                             image.intrinsics),
                           0});
      const std::vector<sp::Detection> found = recognizer.detect(frame, thresholds.front());
      std::printf("image %d: %zu detections at >= %.2f\n", image.image_id, found.size(),
                  thresholds.front());
      for (const sp::LabelledBox& t : truth) {
        double best_iou = 0, best_similarity = 0, similarity_at_truth = 0;
        for (const sp::Detection& d : found) {
          if (d.model != t.label) continue;
          const double overlap = sp::intersection_over_union(box_of(d), t.box);
          if (overlap > best_iou) {
            best_iou = overlap;
            best_similarity = d.similarity;
          }
          if (overlap >= 0.5) similarity_at_truth = std::max(similarity_at_truth, d.similarity);
        }
        double best_anywhere = 0;
        for (const sp::Detection& d : found)
          if (d.model == t.label) best_anywhere = std::max(best_anywhere, d.similarity);
        std::printf(
            "  %-5s box %4.0f %4.0f %3.0f %3.0f  best IoU %.2f (similarity %.2f), best "
            "similarity at IoU>=0.5 %.2f, best anywhere %.2f\n",
            t.label.c_str(), t.box.x, t.box.y, t.box.width, t.box.height, best_iou, best_similarity,
            similarity_at_truth, best_anywhere);
      }
      for (double threshold : thresholds) {
        std::vector<sp::LabelledBox> kept;
        for (const sp::Detection& d : found)
          if (d.similarity >= threshold) kept.push_back({d.model, box_of(d), d.similarity});
        const sp::DetectionScore s = sp::score_detections(kept, truth);
        sp::DetectionScore& total = totals[threshold];
        total.true_positives += s.true_positives;
        total.false_positives += s.false_positives;
        total.missed += s.missed;
      }
    }
    std::printf("%9s %4s %5s %6s %9s %6s\n", "threshold", "TP", "FP", "missed", "precision",
                "recall");
    for (const auto& [threshold, s] : totals)
      std::printf("%9.2f %4d %5d %6d %9.3f %6.3f\n", threshold, s.true_positives, s.false_positives,
                  s.missed, s.precision(), s.recall());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bop_lmo_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
