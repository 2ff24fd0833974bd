// drop_inner_points: the hull of what it keeps is the hull of all the points, vertex for
// vertex, over random clouds (filled, on circles, on grids, collinear, in floats), and it
// keeps few of a filled region's points.
#include "hull_candidates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace scenekb::perception::detail {
namespace {

using Points = std::vector<Eigen::Vector2d>;

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// The reference: Andrew's monotone chain over every point, strictly convex vertices, sorted.
Points hull(Points p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  Points h(2 * p.size());
  std::size_t k = 0;
  for (const auto& q : p) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  std::sort(h.begin(), h.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  return h;
}

Points kept(Points p) {
  drop_inner_points(p, [](const Eigen::Vector2d& v) { return v; });
  return p;
}

Points random_cloud(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> count(0, 3000);
  const int n = count(rng);
  const double scale = std::pow(10.0, std::uniform_real_distribution<double>(-4, 3)(rng));
  const Eigen::Vector2d offset(u(rng) * 100 * scale, u(rng) * 100 * scale);
  Points p;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d v;
    switch (kind) {
      case 0:  // filled square
        v = {u(rng), u(rng)};
        break;
      case 1: {  // on a circle: every point a vertex
        const double a = u(rng) * std::numbers::pi;
        v = {std::cos(a), std::sin(a)};
        break;
      }
      case 2:  // a coarse grid: many collinear points on the border, repeats
        v = {std::round(u(rng) * 4), std::round(u(rng) * 3)};
        break;
      case 3:  // on a line
        v = Eigen::Vector2d(1, 0.37) * u(rng);
        break;
      default:  // a thin rotated strip, in floats as footprints are
        v = Eigen::Rotation2Dd(0.3) * Eigen::Vector2d(u(rng), 1e-3 * u(rng));
        v = v.cast<float>().cast<double>();
    }
    p.push_back(offset + scale * v);
  }
  return p;
}

TEST(DropInnerPoints, TheHullOfWhatIsKeptIsTheHullOfAllThePoints) {
  std::mt19937 rng(20261222);
  for (int trial = 0; trial < 2000; ++trial) {
    const Points p = random_cloud(rng, trial % 5);
    const Points k = kept(p);
    ASSERT_LE(k.size(), p.size());
    ASSERT_EQ(hull(k), hull(p)) << "trial " << trial << ", kind " << trial % 5 << ", " << p.size()
                                << " points";
  }
}

TEST(DropInnerPoints, CloudsFromTheTiniestToTheLargestKeepTheirHull) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), exponent(-120, 120);
  for (int trial = 0; trial < 300; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    Points p;
    for (int i = 0; i < 200; ++i) p.emplace_back(scale * u(rng), scale * u(rng));
    ASSERT_EQ(hull(kept(p)), hull(p)) << "scale " << scale;
  }
}

TEST(DropInnerPoints, PointsOnTheHullsBorderAreKept) {
  // An integer grid (exact arithmetic): the middles of the border's rows and columns are on
  // the hull's edges without being vertices.
  Points p;
  for (int x = 0; x <= 20; ++x)
    for (int y = 0; y <= 10; ++y) p.emplace_back(x, y);
  const Points k = kept(p);
  for (const Eigen::Vector2d& v : p) {
    const bool border = v.x() == 0 || v.x() == 20 || v.y() == 0 || v.y() == 10;
    if (border) {
      EXPECT_NE(std::find(k.begin(), k.end(), v), k.end()) << v.transpose();
    }
  }
  EXPECT_LT(k.size(), p.size() / 2);  // and the inside went
}

TEST(DropInnerPoints, OpenCVsMinimumAreaRectangleIsTheSameInFloats) {
  // Footprints as describe_segment gives them: floats, rotated, across zero, with points a
  // hair inside the border, where a hull taken with float differences is least sure.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 500; ++trial) {
    const double angle = u(rng) * 3, half_x = 0.01 + 0.05 * std::abs(u(rng)),
                 half_y = 0.01 + 0.05 * std::abs(u(rng));
    const Eigen::Vector2d centre(0.03 * u(rng), 0.03 * u(rng));
    const Eigen::Rotation2Dd turn(angle);
    std::vector<cv::Point2f> f;
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector2d v(half_x * u(rng), half_y * u(rng));
      if (i % 10 == 0) v.x() = std::copysign(half_x * (1 - 1e-9 * std::abs(u(rng))), v.x());
      v = centre + turn * v;
      f.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()));
    }
    std::vector<cv::Point2f> k = f;
    drop_inner_points(k, [](const cv::Point2f& q) { return Eigen::Vector2d(q.x, q.y); });
    const cv::RotatedRect a = cv::minAreaRect(f), b = cv::minAreaRect(k);
    ASSERT_EQ(a.center, b.center) << "trial " << trial;
    ASSERT_EQ(a.size, b.size) << "trial " << trial;
    ASSERT_EQ(a.angle, b.angle) << "trial " << trial;
  }
}

TEST(DropInnerPoints, AFilledRegionKeepsFewOfItsPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Points p;
  for (int i = 0; i < 10000; ++i) p.emplace_back(u(rng), 0.5 * u(rng));
  EXPECT_LT(kept(p).size(), 2000U);
}

TEST(DropInnerPoints, TheOrderOfThePointsKeptIsTheirOrderBefore) {
  Points p;
  for (int i = 0; i < 40; ++i) p.emplace_back(std::cos(i * 0.157), std::sin(i * 0.157));
  p.emplace_back(0, 0);  // the centre, well inside
  Points k = kept(p);
  EXPECT_EQ(k.size(), 40U);
  EXPECT_TRUE(std::equal(k.begin(), k.end(), p.begin()));
}

TEST(DropInnerPoints, APointThatIsNotFiniteKeepsThemAll) {
  Points p;
  for (int i = 0; i < 100; ++i) p.emplace_back(i % 10, i / 10);
  p.emplace_back(NAN, 0);
  EXPECT_EQ(kept(p).size(), p.size());
}

}  // namespace
}  // namespace scenekb::perception::detail
