// The frame as OpenCV images: a region's image is that region of the whole frame's image,
// pixel for pixel, for colour and for depth.
#include "cv_images.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace scenekb::perception::detail {
namespace {

RgbdFrame random_frame(int width, int height, std::mt19937& rng) {
  RgbdFrame f;
  f.width = width;
  f.height = height;
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> z(0.2F, 70.0F);  // past 65.535 m: saturated
  for (int i = 0; i < width * height; ++i) {
    f.colors.push_back({static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
                        static_cast<std::uint8_t>(byte(rng))});
    f.points.emplace_back(0.0F, 0.0F, i % 7 == 0 ? NAN : z(rng));
  }
  return f;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(CvImages, ARegionsImageIsThatRegionOfTheWholeFramesImage) {
  std::mt19937 rng(5);
  const RgbdFrame f = random_frame(37, 23, rng);
  const cv::Mat bgr = bgr_image(f), depth = depth_image(f);
  ASSERT_EQ(bgr.size(), cv::Size(37, 23));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(f.colors[0][2], f.colors[0][1], f.colors[0][0]));
  EXPECT_EQ(depth.at<std::uint16_t>(0, 0), 0);  // no depth at pixel 0 (NaN)
  // The last pixel, where a wrong row stride would show.
  const std::size_t last = f.colors.size() - 1;
  EXPECT_EQ(bgr.at<cv::Vec3b>(22, 36),
            cv::Vec3b(f.colors[last][2], f.colors[last][1], f.colors[last][0]));
  EXPECT_EQ(depth.at<std::uint16_t>(22, 36),
            cv::saturate_cast<std::uint16_t>(f.points[last].z() / 0.001));
  std::uniform_int_distribution<int> x(0, 36), y(0, 22);
  for (int trial = 0; trial < 200; ++trial) {
    const int x0 = x(rng), y0 = y(rng);
    const cv::Rect r(x0, y0, 1 + x(rng) % (37 - x0), 1 + y(rng) % (23 - y0));
    EXPECT_TRUE(same(bgr_image(f, r), bgr(r))) << r;
    EXPECT_TRUE(same(depth_image(f, 0.001, r), depth(r))) << r;
  }
}

TEST(CvImages, DepthIsInUnitsOfTheScaleAndSaturates) {
  RgbdFrame f;
  f.width = 3;
  f.height = 1;
  f.colors.assign(3, {0, 0, 0});
  f.points = {{0, 0, 1.2345F}, {0, 0, 80.0F}, {0, 0, INFINITY}};
  const cv::Mat d = depth_image(f);
  EXPECT_EQ(d.at<std::uint16_t>(0, 0), 1235);
  EXPECT_EQ(d.at<std::uint16_t>(0, 1), 65535);
  EXPECT_EQ(d.at<std::uint16_t>(0, 2), 0);
}

}  // namespace
}  // namespace scenekb::perception::detail
