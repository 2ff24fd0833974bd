// Prints, for each mOSD capture given, how the segmenter does against its labels: table
// precision and recall, objects found, segments that merged objects. The figures of
// docs/perception.md. Usage: mosd_report [--euclidean] [--boxes] [--seed R] [--voxel R]
// [--ransac-voxel R]
// [--color-split DEG] [--color-importance W] [--tilings 1|2] FILE.pcd...
// --boxes adds each segment's box (bottom, top, footprint) and, for each labelled object, the
// heights of its labelled points above the fitted plane: what a box's bottom should be.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "eval/label_score.h"
#include "scenekb/perception/pcd.h"
#include "scenekb/perception/segmentation.h"

namespace sp = scenekb::perception;

namespace {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

void print_boxes(const sp::Segmentation& s, const sp::LabelledFrame& input) {
  for (const sp::FoundSegment& f : s.segments) {
    std::map<unsigned, long> count;
    for (int i : f.indices) ++count[input.labels[i] / 10];
    const auto most = std::max_element(count.begin(), count.end(),
                                       [](auto a, auto b) { return a.second < b.second; });
    const scenekb::kb::Segment& g = f.segment;
    std::vector<double> hs;
    hs.reserve(f.indices.size());
    for (int i : f.indices)
      hs.push_back((s.table->table_from_camera * input.frame.points[i].cast<double>()).z());
    std::printf("      heights min %.4f 0.5%% %.4f 2%% %.4f 98%% %.4f max %.4f\n", quantile(hs, 0),
                quantile(hs, 0.005), quantile(hs, 0.02), quantile(hs, 0.98), quantile(hs, 1));
    std::printf(
        "    segment %d (object %u): bottom %.4f top %.4f footprint %.3f x %.3f at (%.3f, %.3f) "
        "hsv %.0f %.2f %.2f\n",
        f.id, most == count.end() ? 0U : most->first, g.centroid.z() - g.extents.z() / 2,
        g.centroid.z() + g.extents.z() / 2, g.extents.x(), g.extents.y(), g.centroid.x(),
        g.centroid.y(), g.hsv.x(), g.hsv.y(), g.hsv.z());
  }
  std::map<unsigned, std::vector<double>> heights;
  for (std::size_t i = 0; i < input.labels.size(); ++i) {
    if (input.labels[i] < 10 || !input.frame.points[i].allFinite()) continue;
    const Eigen::Vector3d q = s.table->table_from_camera * input.frame.points[i].cast<double>();
    heights[input.labels[i] / 10].push_back(q.z());
  }
  for (const auto& [object, h] : heights)
    std::printf("    object %u labelled heights: min %.4f 1%% %.4f 2%% %.4f 98%% %.4f max %.4f\n",
                object, quantile(h, 0), quantile(h, 0.01), quantile(h, 0.02), quantile(h, 0.98),
                quantile(h, 1));
}

}  // namespace

int main(int argc, char** argv) {
  sp::SegmenterOptions options;
  std::vector<std::string> files;
  bool boxes = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--euclidean") == 0) {
      options.clustering = sp::Clustering::kEuclidean;
    } else if (std::strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
      options.seed_resolution = std::stod(argv[++i]);
    } else if (std::strcmp(argv[i], "--ransac-voxel") == 0 && i + 1 < argc) {
      options.voxel_size = std::stod(argv[++i]);
    } else if (std::strcmp(argv[i], "--voxel") == 0 && i + 1 < argc) {
      options.voxel_resolution = std::stod(argv[++i]);
    } else if (std::strcmp(argv[i], "--color-importance") == 0 && i + 1 < argc) {
      options.supervoxel_color_importance = std::stod(argv[++i]);
    } else if (std::strcmp(argv[i], "--color-split") == 0 && i + 1 < argc) {
      options.color_split_hue_deg = std::stod(argv[++i]);
    } else if (std::strcmp(argv[i], "--tilings") == 0 && i + 1 < argc) {
      const std::string tilings = argv[++i];
      if (tilings != "1" && tilings != "2") {
        std::fprintf(stderr, "mosd_report: --tilings takes 1 or 2, not '%s'\n", tilings.c_str());
        return 2;
      }
      options.second_tiling = tilings == "2";
    } else if (std::strcmp(argv[i], "--boxes") == 0) {
      boxes = true;
    } else {
      files.emplace_back(argv[i]);
    }
  }
  std::printf("%-10s %9s %9s %7s %8s %6s %6s\n", "scene", "table P", "table R", "found", "objects",
              "merged", "split");
  for (const std::string& file : files) {
    try {
      const sp::LabelledFrame input = sp::read_pcd(file);
      const sp::Segmentation s = sp::segment_tabletop(input.frame, options);
      const sp::SegmentationScore score = sp::score_segmentation(s, input.frame, input.labels);
      std::string name = file.substr(file.find_last_of('/') + 1);
      std::printf("%-10s %9.4f %9.4f %7d %8zu %6d %6d   segments %zu\n", name.c_str(),
                  score.table_precision, score.table_recall, score.found, score.objects.size(),
                  score.merged_segments, score.split_objects, s.segments.size());
      for (const sp::ObjectScore& o : score.objects)
        std::printf("    object %d: %ld points, segment %d covers %.2f, foreign %.2f%s\n", o.object,
                    o.points, o.best_segment, o.coverage, o.foreign,
                    o.found ? "" : "  (not found)");
      if (boxes && s.table) print_boxes(s, input);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  return 0;
}
