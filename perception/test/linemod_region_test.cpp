// searched_region: the part of an image LINE-MOD searches for a region asked for holds it,
// keeps to the pyramid's grid and to sizes OpenCV's matching can take, for many image sizes
// and pyramids.
#include "linemod_region.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace scenekb::perception::detail {
namespace {

const std::vector<int> kDefaultSteps{5, 8};  // OpenCV's getDefaultLINEMOD()

TEST(LinemodCanSearch, AVgaImageIsSearchableAndA240SquareIsNot) {
  EXPECT_TRUE(linemod_can_search(640, 480, kDefaultSteps));
  EXPECT_TRUE(linemod_can_search(320, 240, kDefaultSteps));
  // 120 columns at the second level: rows that do not start on 16 bytes (it crashed).
  EXPECT_FALSE(linemod_can_search(240, 240, kDefaultSteps));
  EXPECT_FALSE(linemod_can_search(848, 480, kDefaultSteps));
  EXPECT_FALSE(linemod_can_search(0, 480, kDefaultSteps));
  EXPECT_FALSE(linemod_can_search(640, 480, {}));
}

TEST(LinemodGrid, IsTheLeastCommonMultipleOfEachLevelsStepAtFullSize) {
  EXPECT_EQ(linemod_grid(kDefaultSteps), 80);  // lcm(5, 8 * 2)
  EXPECT_EQ(linemod_grid({4}), 4);
  EXPECT_EQ(linemod_refinement_border(kDefaultSteps), 80);  // 16 cells of 5 at level 0
  EXPECT_EQ(linemod_refinement_border({8}), 0);             // one level: no refinement
}

TEST(SearchedRegion, NothingOfTheRegionInTheImageIsNothingToSearch) {
  const int huge = std::numeric_limits<int>::max();
  EXPECT_EQ(searched_region({700, 10, 50, 50}, 640, 480, kDefaultSteps, 131, 131, 32).width, 0);
  EXPECT_EQ(searched_region({10, 10, 0, 5}, 640, 480, kDefaultSteps, 131, 131, 32).width, 0);
  EXPECT_EQ(searched_region({huge, huge, huge, huge}, 640, 480, kDefaultSteps, 1, 1, 32).width, 0);
  EXPECT_EQ(searched_region({-huge, -huge, huge, huge}, 640, 480, kDefaultSteps, 1, 1, 32).width,
            0);  // ends at -1
}

TEST(SearchedRegion, ASmallRegionGrowsToTheLeastSearchableSize) {
  const ImageRegion r = searched_region({300, 200, 40, 40}, 640, 480, kDefaultSteps, 131, 131, 32);
  EXPECT_EQ(r.width, 160);
  EXPECT_EQ(r.height, 160);
  EXPECT_LE(r.x, 300 - 32);
  EXPECT_GE(r.x + r.width, 340 + 32);
}

TEST(SearchedRegion, AnImageOffTheGridIsSearchedWhole) {
  const ImageRegion r = searched_region({10, 10, 20, 20}, 650, 480, kDefaultSteps, 1, 1, 0);
  EXPECT_EQ(r.x, 0);
  EXPECT_EQ(r.width, 650);
  EXPECT_EQ(r.height, 480);
}

// Random images (multiples of the grid up to 4K), pyramids (one to four levels, T from 1 to
// 16, as a template file may have them) and regions: the searched region holds the region
// asked for (clipped, widened by the guard), lies in the image, has its corner on the grid,
// is at least the least size (or the whole image), and is searchable or the whole image.
TEST(SearchedRegion, RandomImagesPyramidsAndRegionsGiveSearchableRegionsThatHoldTheAsked) {
  std::mt19937 random(11);
  for (int round = 0; round < 3000; ++round) {
    std::vector<int> steps(1 + random() % 4);
    for (int& t : steps) t = 1 + static_cast<int>(random() % 16);
    const int grid = linemod_grid(steps);
    if (grid > 4000) continue;
    const int width = grid * (1 + static_cast<int>(random() % std::max(1, 3840 / grid)));
    const int height = grid * (1 + static_cast<int>(random() % std::max(1, 2160 / grid)));
    const ImageRegion wanted{static_cast<int>(random() % (width + 200)) - 100,
                             static_cast<int>(random() % (height + 200)) - 100,
                             static_cast<int>(random() % (width + 1)),
                             static_cast<int>(random() % (height + 1))};
    const int least_w = static_cast<int>(random() % 300),
              least_h = static_cast<int>(random() % 300);
    const int guard = static_cast<int>(random() % 40);
    const ImageRegion r = searched_region(wanted, width, height, steps, least_w, least_h, guard);
    SCOPED_TRACE("round " + std::to_string(round) + ": image " + std::to_string(width) + "x" +
                 std::to_string(height));
    const long long in_x0 = std::max(0, wanted.x), in_y0 = std::max(0, wanted.y);
    const long long in_x1 = std::min<long long>(width, 1LL * wanted.x + wanted.width);
    const long long in_y1 = std::min<long long>(height, 1LL * wanted.y + wanted.height);
    if (in_x1 <= in_x0 || in_y1 <= in_y0) {
      EXPECT_EQ(r.width, 0);
      continue;
    }
    const bool whole = r.x == 0 && r.y == 0 && r.width == width && r.height == height;
    ASSERT_GE(r.x, 0);
    ASSERT_GE(r.y, 0);
    ASSERT_LE(r.x + r.width, width);
    ASSERT_LE(r.y + r.height, height);
    EXPECT_LE(r.x, std::max<long long>(0, in_x0 - guard));
    EXPECT_LE(r.y, std::max<long long>(0, in_y0 - guard));
    EXPECT_GE(r.x + r.width, std::min<long long>(width, in_x1 + guard));
    EXPECT_GE(r.y + r.height, std::min<long long>(height, in_y1 + guard));
    if (!whole) {
      EXPECT_EQ(r.x % grid, 0);
      EXPECT_EQ(r.y % grid, 0);
      EXPECT_GE(r.width, least_w);
      EXPECT_GE(r.height, least_h);
      EXPECT_TRUE(linemod_can_search(r.width, r.height, steps));
    }
  }
}

}  // namespace
}  // namespace scenekb::perception::detail
