// Prints, for each mOSD capture given, how the segmenter does against its labels: table
// precision and recall, objects found, segments that merged objects. The figures of
// docs/perception.md. Usage: mosd_report [--euclidean] FILE.pcd...
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "scenekb/perception/label_score.h"
#include "scenekb/perception/pcd.h"
#include "scenekb/perception/segmentation.h"

namespace sp = scenekb::perception;

int main(int argc, char** argv) {
  sp::SegmenterOptions options;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--euclidean") == 0) {
      options.clustering = sp::Clustering::euclidean;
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
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  return 0;
}
