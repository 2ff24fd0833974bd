// ConvexOutline: which points lie in a convex polygon, against a walk over every edge.
#include "convex_outline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace scenekb::perception::detail {
namespace {

TEST(ConvexOutline, APointInsideASquareIsInAndOneOutsideIsNot) {
  const ConvexOutline square({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_TRUE(square.contains({0.5, 0.5}));
  EXPECT_TRUE(square.contains({1, 0.5}));  // on the border
  EXPECT_TRUE(square.contains({0, 0}));    // a vertex
  EXPECT_FALSE(square.contains({1.5, 0.5}));
  EXPECT_FALSE(square.contains({-0.1, -0.1}));
  // Clockwise vertices describe the same square.
  const ConvexOutline clockwise({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  EXPECT_TRUE(clockwise.contains({0.5, 0.5}));
  EXPECT_FALSE(clockwise.contains({1.5, 0.5}));
}

TEST(ConvexOutline, CollinearAndRepeatedVerticesDoNotWidenTheOutline) {
  // A square with a repeated corner, a vertex in the middle of an edge, and the first
  // vertex again at the end, as a float hull may have them.
  const ConvexOutline square({{0, 0}, {1, 0}, {1, 0}, {1, 0.5}, {1, 1}, {0, 1}, {0, 0}});
  EXPECT_TRUE(square.contains({0.5, 0.5}));
  EXPECT_FALSE(square.contains({0, 3}));
  EXPECT_FALSE(square.contains({2, 0}));
  EXPECT_FALSE(square.contains({-1, -1}));
  // Three collinear vertices: the segment between the ends, not the whole line.
  const ConvexOutline line({{-1, 0}, {0, 0}, {1, 0}});
  EXPECT_TRUE(line.contains({0.5, 0}));
  EXPECT_FALSE(line.contains({5, 0}));
  EXPECT_FALSE(line.contains({-5, 0}));
}

TEST(ConvexOutline, VerticesThatAreNotFiniteAreLeftOutAndANanPointIsNotIn) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const ConvexOutline square({{0, 0}, {nan, 0}, {1, 0}, {1, 1}, {inf, inf}, {0, 1}});
  EXPECT_TRUE(square.contains({0.5, 0.5}));
  EXPECT_FALSE(square.contains({5, 0.5}));
  EXPECT_FALSE(square.contains({nan, 0.5}));
}

TEST(ConvexOutline, AnOutlineOfFewerThanThreeVerticesHoldsThePointsOnIt) {
  EXPECT_FALSE(ConvexOutline({}).contains({0, 0}));
  EXPECT_TRUE(ConvexOutline({{1, 1}}).contains({1, 1}));
  EXPECT_FALSE(ConvexOutline({{1, 1}}).contains({1, 2}));
  const ConvexOutline segment({{0, 0}, {2, 0}});
  EXPECT_TRUE(segment.contains({1, 0}));
  EXPECT_FALSE(segment.contains({3, 0}));
  EXPECT_FALSE(segment.contains({1, 0.5}));
}

// Random convex polygons (points of an ellipse at sorted random angles, so that each is
// convex) and random points: the same answer as testing the point against every edge, for
// points not within a hair of the border, where rounding may go either way.
TEST(ConvexOutline, RandomPolygonsAgreeWithAWalkOverEveryEdge) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int round = 0; round < 200; ++round) {
    const int n = 3 + static_cast<int>(random() % 40);
    std::vector<double> angles(static_cast<std::size_t>(n));
    for (double& a : angles) a = unit(random) * 2 * std::numbers::pi;
    std::sort(angles.begin(), angles.end());
    angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
    const double rx = 0.2 + unit(random), ry = 0.2 + unit(random);
    const Eigen::Vector2d centre(unit(random) * 4 - 2, unit(random) * 4 - 2);
    std::vector<Eigen::Vector2d> vertices;
    vertices.reserve(angles.size());
    for (double a : angles)
      vertices.push_back(centre + Eigen::Vector2d(rx * std::cos(a), ry * std::sin(a)));
    if (vertices.size() < 3) continue;
    if (round % 2 == 1) std::reverse(vertices.begin(), vertices.end());
    const ConvexOutline outline(vertices);
    // Counter-clockwise by construction for even rounds; the walk takes either order.
    auto walk = [&](const Eigen::Vector2d& p, double& nearest_border) {
      int left = 0, right = 0;
      nearest_border = 1e9;
      for (std::size_t k = 0; k < vertices.size(); ++k) {
        const Eigen::Vector2d& a = vertices[k];
        const Eigen::Vector2d& b = vertices[(k + 1) % vertices.size()];
        const double c = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
        nearest_border = std::min(nearest_border, std::abs(c) / (b - a).norm());
        (c >= 0 ? left : right) += 1;
      }
      return left == 0 || right == 0;
    };
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector2d p = centre + Eigen::Vector2d((unit(random) * 2 - 1) * 1.5 * rx,
                                                         (unit(random) * 2 - 1) * 1.5 * ry);
      double border = 0;
      const bool expected = walk(p, border);
      if (border < 1e-9) continue;
      ASSERT_EQ(outline.contains(p), expected) << "round " << round << " point " << k;
    }
  }
}

}  // namespace
}  // namespace scenekb::perception::detail
