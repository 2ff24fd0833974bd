// group_convex: LCCP's grouping and small-part merge, in an order of the graph alone.
#include "convex_grouping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

namespace scenekb::perception::detail {
namespace {

Tiling::Edge joins(int a, int b) { return {a, b, true, false}; }
Tiling::Edge parts(int a, int b) { return {a, b, false, true}; }

TEST(GroupConvex, PartsAreTheComponentsOfJoiningEdgesNumberedByTheirLowestSupervoxel) {
  // 0-2-4 joined, 1-3 joined, 5 alone; 2 and 3 adjacent but parted.
  const std::vector<Tiling::Edge> e = {joins(4, 2), joins(3, 1), parts(2, 3), joins(0, 2)};
  EXPECT_EQ(group_convex(6, e, 0), (std::vector<int>{1, 2, 1, 2, 1, 3}));
}

TEST(GroupConvex, TheOrderOfTheEdgesDoesNotChangeTheParts) {
  // A random graph of 200 supervoxels; its edges shuffled give the same parts, merged too.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> v(0, 199), coin(0, 3);
  std::vector<Tiling::Edge> e;
  e.reserve(400);
  for (int k = 0; k < 400; ++k) e.push_back({v(rng), v(rng), coin(rng) != 0, false});
  const std::vector<int> reference = group_convex(200, e, 3);
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(e.begin(), e.end(), rng);
    for (Tiling::Edge& x : e)
      if (coin(rng) == 0) std::swap(x.a, x.b);
    EXPECT_EQ(group_convex(200, e, 3), reference);
  }
}

TEST(GroupConvex, ASmallPartJoinsItsLargestNeighbourAcrossAPartingEdge) {
  // 0-1-2 a part of three, 3-4 of two, 5 of one beside both; at most one supervoxel is
  // small: 5 joins the part of three (its largest neighbour).
  const std::vector<Tiling::Edge> e = {joins(0, 1), joins(1, 2), joins(3, 4),
                                       parts(5, 2), parts(5, 3), parts(2, 3)};
  EXPECT_EQ(group_convex(6, e, 1), (std::vector<int>{1, 1, 1, 2, 2, 1}));
  // At most two are small: 3-4 joins the part of three too, after 5 joined it.
  EXPECT_EQ(group_convex(6, e, 2), (std::vector<int>{1, 1, 1, 1, 1, 1}));
}

TEST(GroupConvex, OfNeighboursOfEqualSizeASmallPartJoinsTheLowestNumbered) {
  // 0 alone, between the parts {1, 2} and {3, 4}.
  const std::vector<Tiling::Edge> e = {joins(1, 2), joins(3, 4), parts(0, 3), parts(0, 1)};
  EXPECT_EQ(group_convex(5, e, 1), (std::vector<int>{1, 1, 1, 2, 2}));
}

TEST(GroupConvex, APartWithNoNeighbourStaysHoweverSmall) {
  EXPECT_EQ(group_convex(3, {joins(0, 1)}, 5), (std::vector<int>{1, 1, 2}));
}

TEST(GroupConvex, AChainOfAMillionSupervoxelsIsOnePartWithoutRecursion) {
  // PCL's grouping recursed once per supervoxel: a chain this long overflowed its stack.
  const std::size_t n = 1000000;
  std::vector<Tiling::Edge> e;
  e.reserve(n - 1);
  for (std::size_t k = 1; k < n; ++k)
    e.push_back(joins(static_cast<int>(k - 1), static_cast<int>(k)));
  const std::vector<int> part = group_convex(n, e, 0);
  EXPECT_TRUE(std::all_of(part.begin(), part.end(), [](int p) { return p == 1; }));
}

TEST(GroupConvex, AnEdgeToASupervoxelThatIsNotThereIsRefused) {
  EXPECT_THROW((void)group_convex(2, {joins(0, 2)}, 0), std::invalid_argument);
  EXPECT_THROW((void)group_convex(2, {joins(-1, 1)}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace scenekb::perception::detail
