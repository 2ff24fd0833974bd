// reconcile_tilings: the parts two tilings of supervoxels agree on, and which of their
// disagreements part objects.
#include "tiling_consensus.h"

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

namespace scenekb::perception::detail {
namespace {

// A tiling of points where supervoxel s holds points [s * per, (s + 1) * per) and part[s]
// is its part.
Tiling tiling(const std::vector<int>& part_of_supervoxel, int per,
              std::vector<Tiling::Edge> edges) {
  Tiling t;
  for (std::size_t s = 0; s < part_of_supervoxel.size(); ++s)
    for (int i = 0; i < per; ++i) {
      t.supervoxel.push_back(static_cast<int>(s));
      t.part.push_back(part_of_supervoxel[s]);
    }
  t.edges = std::move(edges);
  return t;
}

constexpr Tiling::Edge joins(int a, int b) { return {a, b, true, false}; }
constexpr Tiling::Edge concave(int a, int b) { return {a, b, false, true}; }  // it parts

// Whether two labellings group the points alike (the same partition, ids aside).
bool same_partition(const std::vector<int>& x, const std::vector<int>& y) {
  if (x.size() != y.size()) return false;
  std::map<int, int> x_to_y, y_to_x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if ((x[i] < 0) != (y[i] < 0)) return false;
    if (x[i] < 0) continue;
    const auto forth = x_to_y.emplace(x[i], y[i]).first;
    const auto back = y_to_x.emplace(y[i], x[i]).first;
    if (forth->second != y[i] || back->second != x[i]) return false;
  }
  return true;
}

// Two objects, supervoxels 0-1 and 2-3, joined by one convex edge (1-2) among concave ones.
// The second tiling parts them.
TEST(ReconcileTilings, AJoinAlongMostlyConcaveEdgesYieldsToATilingThatParts) {
  const Tiling straddling = tiling(
      {0, 0, 0, 0}, 10, {joins(0, 1), joins(2, 3), joins(1, 2), concave(0, 2), concave(1, 3)});
  const Tiling parting = tiling({0, 0, 1, 1}, 10, {joins(0, 1), joins(2, 3), concave(1, 2)});
  const std::vector<int> part = reconcile_tilings(straddling, parting, 0);
  EXPECT_TRUE(same_partition(part, parting.part));
}

// One box: the second tiling leaves its top (0-1) and its side (2-3) unjoined at a sharp
// edge, which the first joins along convex edges.
TEST(ReconcileTilings, AJoinAlongConvexEdgesSurvivesATilingThatParts) {
  const Tiling joining =
      tiling({0, 0, 0, 0}, 10, {joins(0, 1), joins(2, 3), joins(1, 2), joins(0, 3)});
  const Tiling parting = tiling({0, 0, 1, 1}, 10, {joins(0, 1), joins(2, 3), {1, 2, false, false}});
  const std::vector<int> part = reconcile_tilings(joining, parting, 0);
  EXPECT_TRUE(same_partition(part, joining.part));
  // Either way round.
  EXPECT_TRUE(same_partition(reconcile_tilings(parting, joining, 0), joining.part));
}

TEST(ReconcileTilings, TilingsThatAgreeGiveTheirParts) {
  const Tiling t = tiling({0, 1, 1, 2}, 5, {joins(1, 2), concave(0, 1), concave(2, 3)});
  EXPECT_TRUE(same_partition(reconcile_tilings(t, t, 0), t.part));
}

TEST(ReconcileTilings, ASmallPartBothTilingsAgreeOnStays) {
  const Tiling t = tiling({0, 0, 1}, 3, {joins(0, 1), concave(1, 2)});
  EXPECT_TRUE(same_partition(reconcile_tilings(t, t, 3), t.part));
}

// A strip between the two tilings' borders that is the majority of no supervoxel in either
// has no border to be joined by: it is left to be placed, not made a part of its own.
TEST(ReconcileTilings, APieceThatIsNoSupervoxelsMajorityIsLeftForTheCallerToPlace) {
  Tiling first, second;
  for (int i = 0; i < 100; ++i) {
    first.supervoxel.push_back(i < 20 ? 0 : (i < 50 ? 1 : 2));
    first.part.push_back(i < 50 ? 0 : 1);
    second.supervoxel.push_back(i < 37 ? 0 : (i < 70 ? 1 : 2));
    second.part.push_back(i < 37 ? 0 : 1);
  }
  first.edges = {joins(0, 1), concave(1, 2)};
  second.edges = {concave(0, 1), joins(1, 2)};
  const std::vector<int> part = reconcile_tilings(first, second, 5);
  for (int i = 37; i < 50; ++i) EXPECT_LT(part[static_cast<std::size_t>(i)], 0) << "point " << i;
  std::vector<int> placed = part;
  place_by_supervoxel(placed, second.supervoxel);
  std::map<int, int> parts;
  for (int p : placed) ++parts[p];
  EXPECT_EQ(parts.count(-1), 0U);
  EXPECT_EQ(parts.size(), 2U);
}

TEST(ReconcileTilings, APieceOfAtMostTheLeastSizeIsLeftForTheCallerToPlace) {
  // The tilings disagree about supervoxel 1's last 3 points.
  Tiling first = tiling({0, 0, 1}, 10, {joins(0, 1), concave(1, 2)});
  Tiling second = first;
  for (int i = 17; i < 20; ++i) second.part[static_cast<std::size_t>(i)] = 1;
  const std::vector<int> part = reconcile_tilings(first, second, 3);
  for (int i = 0; i < 30; ++i)
    EXPECT_EQ(part[static_cast<std::size_t>(i)] < 0, i >= 17 && i < 20) << "point " << i;
}

TEST(ReconcileTilings, APointWithoutAPartInEitherTilingIsLeftForTheCallerToPlace) {
  Tiling first = tiling({0, 0}, 4, {joins(0, 1)});
  Tiling second = first;
  first.part[1] = -1;
  second.part[6] = -1;
  second.supervoxel[6] = -1;
  const std::vector<int> part = reconcile_tilings(first, second, 0);
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(part[static_cast<std::size_t>(i)] < 0, i == 1 || i == 6) << "point " << i;
}

TEST(ReconcileTilings, TilingsOfDifferentPointsOrOutOfRangeIndicesAreRefused) {
  const Tiling t = tiling({0, 0}, 3, {joins(0, 1)});
  EXPECT_THROW(reconcile_tilings(t, tiling({0}, 3, {}), 0), std::invalid_argument);
  EXPECT_THROW(reconcile_tilings(t, tiling({0, 0}, 3, {{-1, 0, true, false}}), 0),
               std::invalid_argument);
  Tiling bad = t;
  bad.supervoxel[0] = -2;
  EXPECT_THROW(reconcile_tilings(t, bad, 0), std::invalid_argument);
  // Indices that would overflow, or ask for more supervoxels than there are points.
  bad = t;
  bad.supervoxel[0] = std::numeric_limits<int>::max();
  EXPECT_THROW(reconcile_tilings(t, bad, 0), std::invalid_argument);
  EXPECT_THROW(reconcile_tilings(t, tiling({0, 0}, 3, {joins(0, 6)}), 0), std::invalid_argument);
  std::vector<int> part{0, -1};
  EXPECT_THROW(place_by_supervoxel(part, {0, std::numeric_limits<int>::max()}),
               std::invalid_argument);
}

TEST(PlaceBySupervoxel, APointOfNoPartTakesThePartMostOfItsSupervoxelIsIn) {
  std::vector<int> part{0, 0, 1, -1, 2, -1, -1};
  const std::vector<int> supervoxel{0, 0, 0, 0, 1, 2, -1};
  place_by_supervoxel(part, supervoxel);
  // Point 3 joins supervoxel 0's majority; supervoxel 2 has no placed point, and point 6 no
  // supervoxel: both stay for the caller.
  EXPECT_EQ(part, (std::vector<int>{0, 0, 1, 0, 2, -1, -1}));
  EXPECT_THROW(place_by_supervoxel(part, {0}), std::invalid_argument);
}

// Random tilings of one set of points. The result does not depend on which tiling comes
// first; a tiling reconciled with itself is itself, at any least size; points both tilings
// put in one part stay together; a small piece where they disagree is left to be placed;
// and two points end in one part only when a chain of points links them, each link in one
// part of either tiling.
TEST(ReconcileTilings, RandomTilingsReconcileEitherWayRoundBetweenTheirAgreementAndTheirUnion) {
  std::mt19937 random(12345);
  for (int round = 0; round < 300; ++round) {
    const int supervoxels = 2 + static_cast<int>(random() % 12);
    const int per = 1 + static_cast<int>(random() % 4);
    // Each tiling its own supervoxels: runs of points of random lengths, each of a random
    // part (or none), so that one tiling's supervoxels straddle the other's pieces.
    auto random_tiling = [&] {
      Tiling t;
      const auto points = static_cast<std::size_t>(supervoxels) * static_cast<std::size_t>(per);
      int s = -1, p = 0;
      for (std::size_t i = 0; i < points; ++i) {
        if (i == 0 || random() % static_cast<unsigned>(per + 1) == 0) {
          ++s;
          p = random() % 10 == 0 ? -1 : static_cast<int>(random() % 4);
        }
        t.supervoxel.push_back(s);
        t.part.push_back(p);
      }
      for (int a = 0; a <= s; ++a)
        for (int b = a + 1; b <= s; ++b)
          if (random() % 3 == 0) t.edges.push_back({a, b, random() % 2 == 0, random() % 2 == 0});
      return t;
    };
    const Tiling x = random_tiling(), y = random_tiling();
    const auto least = static_cast<std::size_t>(random() % 3);
    const std::vector<int> xy = reconcile_tilings(x, y, least);
    ASSERT_TRUE(same_partition(xy, reconcile_tilings(y, x, least))) << "round " << round;
    ASSERT_TRUE(same_partition(reconcile_tilings(x, x, least), x.part)) << "round " << round;

    const std::size_t n = xy.size();
    std::vector<std::size_t> linked(n);  // union of the two tilings' parts, by union-find
    for (std::size_t i = 0; i < n; ++i) linked[i] = i;
    auto root = [&](std::size_t v) {
      while (linked[v] != v) v = linked[v] = linked[linked[v]];
      return v;
    };
    std::map<std::pair<int, int>, std::size_t> piece_size;
    for (std::size_t i = 0; i < n; ++i)
      if (x.part[i] >= 0 && y.part[i] >= 0) ++piece_size[{x.part[i], y.part[i]}];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (x.part[i] >= 0 && y.part[i] >= 0 && x.part[j] >= 0 && y.part[j] >= 0 &&
            (x.part[i] == x.part[j] || y.part[i] == y.part[j]))
          linked[root(i)] = root(j);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        if (xy[i] < 0 || xy[j] < 0) continue;
        if (x.part[i] == x.part[j] && y.part[i] == y.part[j]) {
          EXPECT_EQ(xy[i], xy[j]) << "round " << round << ": one piece parted";
        }
        if (xy[i] == xy[j]) {
          EXPECT_EQ(root(i), root(j)) << "round " << round << ": joined with no link";
        }
      }
    std::map<int, std::size_t> x_size, y_size;
    for (std::size_t i = 0; i < n; ++i)
      if (x.part[i] >= 0 && y.part[i] >= 0) ++x_size[x.part[i]], ++y_size[y.part[i]];
    for (std::size_t i = 0; i < n; ++i)
      if (x.part[i] >= 0 && y.part[i] >= 0) {
        const std::size_t size = piece_size.at({x.part[i], y.part[i]});
        const bool disagreement =
            size <= least && (size < x_size.at(x.part[i]) || size < y_size.at(y.part[i]));
        if (disagreement) {
          EXPECT_LT(xy[i], 0) << "round " << round << ": a small disagreement kept";
        }
      }
  }
}

}  // namespace
}  // namespace scenekb::perception::detail
