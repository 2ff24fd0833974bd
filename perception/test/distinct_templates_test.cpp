// DistinctTemplates: a template is a repeat of an earlier one exactly when every part has
// the same size, pyramid level and features, whatever their order.
#include "distinct_templates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace scenekb::perception::detail {
namespace {

using Parts = std::vector<cv::linemod::Template>;

cv::linemod::Template part(int width, int height, int level,
                           std::vector<cv::linemod::Feature> features) {
  cv::linemod::Template t;
  t.width = width;
  t.height = height;
  t.pyramid_level = level;
  t.features = std::move(features);
  return t;
}

// A template of two modalities at two levels, as cv::linemod's default detector makes.
Parts four_parts() {
  return {part(30, 40, 0, {{1, 2, 3}, {4, 5, 6}, {7, 8, 0}}), part(30, 40, 0, {{2, 2, 1}}),
          part(15, 20, 1, {{0, 1, 2}, {3, 4, 5}}), part(15, 20, 1, {{1, 1, 7}})};
}

TEST(DistinctTemplates, TheFirstTemplateIsNewAndTheSameOneAgainIsNot) {
  DistinctTemplates seen;
  EXPECT_TRUE(seen.insert(four_parts()));
  EXPECT_FALSE(seen.insert(four_parts()));
}

TEST(DistinctTemplates, FeaturesInAnotherOrderAreTheSameTemplate) {
  DistinctTemplates seen;
  ASSERT_TRUE(seen.insert(four_parts()));
  Parts shuffled = four_parts();
  std::reverse(shuffled[0].features.begin(), shuffled[0].features.end());
  std::rotate(shuffled[2].features.begin(), shuffled[2].features.begin() + 1,
              shuffled[2].features.end());
  EXPECT_FALSE(seen.insert(shuffled));
}

TEST(DistinctTemplates, ADifferenceInAnyPartMakesANewTemplate) {
  DistinctTemplates seen;
  ASSERT_TRUE(seen.insert(four_parts()));
  auto changed = [](auto edit) {
    Parts p = four_parts();
    edit(p);
    return p;
  };
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p[3].features[0].label = 6; })));
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p[0].features[1].x += 1; })));
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p[2].features[0].y += 1; })));
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p[1].width = 31; })));
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p[1].height = 41; })));
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p[2].pyramid_level = 0; })));
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p[0].features.pop_back(); })));
  EXPECT_TRUE(seen.insert(changed([](Parts& p) { p.pop_back(); })));
  // Each of those is remembered too.
  EXPECT_FALSE(seen.insert(changed([](Parts& p) { p[1].width = 31; })));
}

TEST(DistinctTemplates, OnePartsFeaturesDoNotReadAsTheNextPartsHeader) {
  // Written one after the other without counts, both would read 9 9 0 1 1 1 9 9 0.
  DistinctTemplates seen;
  EXPECT_TRUE(seen.insert({part(9, 9, 0, {{1, 1, 1}}), part(9, 9, 0, {})}));
  EXPECT_TRUE(seen.insert({part(9, 9, 0, {}), part(1, 1, 1, {{9, 9, 0}})}));
}

}  // namespace
}  // namespace scenekb::perception::detail
