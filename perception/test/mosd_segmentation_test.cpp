// The segmenter against the labels of every mOSD capture in ../shared/data: the table plane's
// inliers are the table's points, and splitting clusters at concave edges finds objects that
// Euclidean clusters merge. The per-scene figures are in docs/perception.md
// (perception/bench/mosd_report prints them).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "eval/label_score.h"
#include "mosd_test_support.h"
#include "scenekb/perception/pcd.h"

namespace scenekb::perception {
namespace {

std::vector<std::filesystem::path> captures(const std::filesystem::path& data) {
  std::vector<std::filesystem::path> out;
  for (const char* dir : {"mOSD/test", "mOSD/learn"}) {
    if (!std::filesystem::is_directory(data / dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(data / dir))
      if (entry.path().extension() == ".pcd") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(MosdSegmentation, TheTablePlaneIsTheTablesLabelledPointsInEveryCapture) {
  const auto data = testing::shared_data();
  if (!data) GTEST_SKIP() << testing::kNoDataMessage;
  const auto files = captures(*data);
  ASSERT_GE(files.size(), 10U);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const LabelledFrame input = read_pcd(file.string());
    const Segmentation s = segment_tabletop(input.frame);
    ASSERT_TRUE(s.table.has_value());
    const SegmentationScore score = score_segmentation(s, input.frame, input.labels);
    EXPECT_GE(score.table_precision, 0.98);
    EXPECT_GE(score.table_recall, 0.99);
  }
}

// The parts of a segmentation, each as its sorted point indices, in id order.
std::vector<std::vector<int>> parts_of(const Segmentation& s) {
  std::vector<std::vector<int>> out;
  for (const FoundSegment& f : s.segments) {
    out.push_back(f.indices);
    std::sort(out.back().begin(), out.back().end());
  }
  return out;
}

// PCL's LCCP ordered its supervoxels by heap address, so a second run in one process, on a
// heap the first left otherwise, could part a cluster differently (learn20's stack, under
// ASan). Between the runs here, thousands of small blocks are allocated and freed in a
// shuffled order, as another run would leave the heap. glibc's allocator gave LCCP's
// vertices ascending addresses all the same: with LCCP's grouping, this test failed on
// learn20 under valgrind, not in a plain build (CI's ASan build runs it too; ASan is where
// the defect was first seen).
TEST(MosdSegmentation, EveryCaptureSegmentedTwiceInOneProcessGivesTheSamePartsPointForPoint) {
  const auto data = testing::shared_data();
  if (!data) GTEST_SKIP() << testing::kNoDataMessage;
  std::mt19937 rng(3);
  for (const auto& file : captures(*data)) {
    SCOPED_TRACE(file.string());
    const LabelledFrame input = read_pcd(file.string());
    const std::vector<std::vector<int>> first = parts_of(segment_tabletop(input.frame));
    std::vector<std::unique_ptr<char[]>> blocks;
    blocks.reserve(20000);
    for (int k = 0; k < 20000; ++k)
      blocks.push_back(std::make_unique<char[]>(static_cast<std::size_t>(48 + (k % 5) * 16)));
    std::shuffle(blocks.begin(), blocks.end(), rng);
    blocks.resize(blocks.size() / 2);
    EXPECT_EQ(parts_of(segment_tabletop(input.frame)), first);
  }
}

TEST(MosdSegmentation, SplittingAtConcaveEdgesSeparatesObjectsThatEuclideanClustersMerge) {
  const auto data = testing::shared_data();
  if (!data) GTEST_SKIP() << testing::kNoDataMessage;
  SegmenterOptions euclidean;
  euclidean.clustering = Clustering::kEuclidean;
  int objects = 0, found_convex = 0, found_euclidean = 0, merged_convex = 0, merged_euclidean = 0;
  for (const auto& file : captures(*data)) {
    const LabelledFrame input = read_pcd(file.string());
    const SegmentationScore convex =
        score_segmentation(segment_tabletop(input.frame), input.frame, input.labels);
    const SegmentationScore plain =
        score_segmentation(segment_tabletop(input.frame, euclidean), input.frame, input.labels);
    objects += static_cast<int>(convex.objects.size());
    found_convex += convex.found;
    found_euclidean += plain.found;
    merged_convex += convex.merged_segments;
    merged_euclidean += plain.merged_segments;
  }
  ASSERT_GT(objects, 30);
  // Measured: 34 of 37 objects found against 12 and 1 merge against 11 when written; 35 of 37
  // since supervoxels weigh colour and strong hue edges cut (test45's split object whole);
  // 37 of 37 and no merge since a second tiling checks the first (test21's overhang).
  EXPECT_EQ(found_convex, objects);
  EXPECT_EQ(merged_convex, 0);
  EXPECT_LT(found_euclidean, objects / 2);
  EXPECT_LT(merged_convex, merged_euclidean);
}

// test21: a box lying on another and overhanging its edge. One tiling of supervoxels joins
// them through a supervoxel that straddles both; the second tiling parts them.
TEST(MosdSegmentation, ASecondTilingPartsTheOverhangingBoxThatOneTilingMerges) {
  const auto data = testing::shared_data();
  if (!data) GTEST_SKIP() << testing::kNoDataMessage;
  const LabelledFrame input = read_pcd((*data / "mOSD/test/test21.pcd").string());
  SegmenterOptions one;
  one.second_tiling = false;
  const SegmentationScore with_one =
      score_segmentation(segment_tabletop(input.frame, one), input.frame, input.labels);
  const SegmentationScore with_two =
      score_segmentation(segment_tabletop(input.frame), input.frame, input.labels);
  EXPECT_EQ(with_one.merged_segments, 1);
  EXPECT_EQ(with_two.merged_segments, 0);
  EXPECT_EQ(with_two.found, static_cast<int>(with_two.objects.size()));
}

}  // namespace
}  // namespace scenekb::perception
