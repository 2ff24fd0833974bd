// write_annotated's outlines: each drawn as the convex hull of its points, in its style's
// colour (seen, not seen, remembered), the rest of the image left as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scenekb/perception/images.h"

namespace scenekb::perception {
namespace {

namespace fs = std::filesystem;

RgbdFrame grey_frame(int width, int height) {
  RgbdFrame f;
  f.width = width;
  f.height = height;
  Intrinsics intrinsics;
  intrinsics.width = width;
  intrinsics.height = height;
  intrinsics.cx = (width - 1) / 2.0;
  intrinsics.cy = (height - 1) / 2.0;
  f.intrinsics = intrinsics;
  f.points.assign(static_cast<std::size_t>(width) * height, Eigen::Vector3f(0, 0, 1));
  f.colors.assign(static_cast<std::size_t>(width) * height, Rgb{100, 100, 100});
  return f;
}

class Outlines : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(path_); }
  RgbdFrame drawn(const Annotation& a) {
    write_annotated(path_, grey_frame(160, 120), a);
    return read_color_image(path_);
  }
  static const Rgb& at(const RgbdFrame& f, int x, int y) {
    return f.colors[(static_cast<std::size_t>(y) * f.width) + x];
  }
  // One file a test: ctest runs them in parallel.
  std::string path_ =
      (fs::temp_directory_path() /
       ("scenekb_outlines_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".png"))
          .string();
};

TEST_F(Outlines, EachStyleIsDrawnInItsColourAlongTheHullOfItsPoints) {
  Annotation a;
  // A square given as its corners in no order, plus a point inside (not on the hull).
  a.outlines.push_back(
      {{{20, 20}, {60, 60}, {60, 20}, {20, 60}, {40, 40}}, Annotation::Outline::Style::kSeen, ""});
  a.outlines.push_back({{{90, 20}, {130, 20}, {130, 60}}, Annotation::Outline::Style::kUnseen, ""});
  a.outlines.push_back(
      {{{20, 80}, {60, 80}, {60, 110}, {20, 110}}, Annotation::Outline::Style::kRemembered, ""});
  const RgbdFrame f = drawn(a);
  EXPECT_EQ(at(f, 40, 20), (Rgb{0, 220, 0}));       // the seen square's top edge
  EXPECT_EQ(at(f, 20, 40), (Rgb{0, 220, 0}));       // its left edge
  EXPECT_EQ(at(f, 40, 40), (Rgb{100, 100, 100}));   // inside: as it was
  EXPECT_EQ(at(f, 130, 40), (Rgb{255, 165, 0}));    // the unseen triangle's right edge
  EXPECT_EQ(at(f, 40, 110), (Rgb{160, 160, 160}));  // the remembered square's bottom edge
  EXPECT_EQ(at(f, 80, 100), (Rgb{100, 100, 100}));  // away from every outline
}

TEST_F(Outlines, PointsThatAreNotFiniteAreLeftOutAndTooFewPointsDrawNothing) {
  Annotation a;
  a.outlines.push_back({{{20, 20}, {std::nan(""), 5}}, Annotation::Outline::Style::kSeen, ""});
  a.outlines.push_back(
      {{{1e300, 1e300}, {-1e300, 0}, {30, 30}}, Annotation::Outline::Style::kSeen, ""});
  const RgbdFrame f = drawn(a);
  EXPECT_EQ(at(f, 20, 20), (Rgb{100, 100, 100}));  // one finite point: no outline
}

}  // namespace
}  // namespace scenekb::perception
