// PCD files are checked to the letter before PCL reads them: what PCL would crash on, read
// out of bounds or turn into a garbage cloud is refused with the file and the line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "scenekb/perception/errors.h"
#include "scenekb/perception/pcd.h"

namespace scenekb::perception {
namespace {

using ::testing::HasSubstr;

class PcdFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("scenekb_pcd_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".pcd");
  }
  void TearDown() override { std::filesystem::remove(path_); }

  // A header of x y z floats, with `lines` replacing the defaults of the same key.
  static std::string header(const std::string& count = "1 1 1", long width = 3,
                            const std::string& data = "ascii", const std::string& type = "F F F") {
    return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE " + type + "\nCOUNT " + count +
           "\nWIDTH " + std::to_string(width) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
           std::to_string(width) + "\nDATA " + data + "\n";
  }
  void write(const std::string& text) { std::ofstream(path_, std::ios::binary) << text; }
  std::string error() {
    try {
      (void)read_pcd(path_.string());
    } catch (const PerceptionError& e) {
      return e.what();
    }
    return "no error";
  }
  std::filesystem::path path_;
};

constexpr const char* kThreePoints = "0 0 1\n1 0 1\n0 1 1\n";

TEST_F(PcdFiles, AGoodAsciiCloudIsRead) {
  write(header() + kThreePoints);
  const LabelledFrame f = read_pcd(path_.string());
  ASSERT_EQ(f.frame.size(), 3U);
  EXPECT_FLOAT_EQ(f.frame.points[1].x(), 1.0F);
}

TEST_F(PcdFiles, PointsComeInTheSensorsFrameWhicheverViewpointTheFileHas) {
  // The sensor 2 m up the file's z axis, turned half a turn about x: it looks down.
  write(
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 2 0 1 0 "
      "0\nPOINTS 1\nDATA ascii\n0.1 0.2 0.5\n");
  const LabelledFrame f = read_pcd(path_.string());
  ASSERT_EQ(f.frame.size(), 1U);
  EXPECT_TRUE(f.frame.points[0].isApprox(Eigen::Vector3f(0.1F, -0.2F, 1.5F)))
      << f.frame.points[0].transpose();
}

TEST_F(PcdFiles, ANegativeCountIsRefusedAtItsLine) {
  // PCL drops the field with a warning, then crashes.
  write(header("-1 1 1") + kThreePoints);
  EXPECT_THAT(error(), HasSubstr(path_.string() + ":6:1: error: COUNT must be within 1.."));
}

TEST_F(PcdFiles, ACompressedBodyWhoseSizesDisagreeWithTheHeaderIsRefused) {
  // Both size words 0: PCL warns "data corruption?" and reads out of bounds.
  write(header("1 1 1", 100, "binary_compressed") + std::string(8, '\0'));
  EXPECT_THAT(error(), HasSubstr("unpacks to 0 bytes, the header describes 1200"));
}

TEST_F(PcdFiles, ABinaryBodyOfAnotherSizeThanTheHeaderIsRefused) {
  write(header("1 1 1", 4, "binary") + std::string(36, '\0'));  // 3 points of 12 bytes
  EXPECT_THAT(error(), HasSubstr("the binary body has 36 bytes, the header describes 48"));
}

TEST_F(PcdFiles, AHeaderWhoseDataLineEndsTheFileHasAnEmptyBody) {
  std::string text = header("1 1 1", 3, "binary");
  text.pop_back();  // no newline after DATA: the stream ends inside the header's last line
  write(text);
  EXPECT_THAT(error(), HasSubstr("the binary body has 0 bytes, the header describes 36"));
}

TEST_F(PcdFiles, AColorOfATypePclWouldDropIsRefusedNotBlackened) {
  write(
      "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F I\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
      "ascii\n0 0 1 255\n");
  EXPECT_THAT(error(), HasSubstr(":3:1: error: field 'rgb' must be of TYPE F or U, not I"));
  write(
      "FIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
      "ascii\n0 0 1 255\n");
  EXPECT_THAT(error(), HasSubstr(":3:1: error: field 'rgba' must be of TYPE U, not F"));
}

TEST_F(PcdFiles, CoordinatesThatAreNotFourByteFloatsAreRefused) {
  // PCL would find no float x and leave every coordinate zero.
  write(header("1 1 1", 3, "ascii", "U F F") + kThreePoints);
  EXPECT_THAT(error(), HasSubstr("field 'x' must be one 4-byte float"));
}

TEST_F(PcdFiles, AsciiValuesThatAreNotNumbersOrTooFewAreRefusedAtTheirLine) {
  write(header() + "0 0 1\nabc 0 1\n0 1 1\n");
  EXPECT_THAT(error(), HasSubstr(":13:1: error: 'abc' is not a number"));
  write(header() + "0 0 1\n0 1\n0 1 1\n");
  EXPECT_THAT(error(), HasSubstr(":13:1: error: 2 values, the fields take 3"));
  write(header() + "0 0 1\n0 1 1\n");
  EXPECT_THAT(error(), HasSubstr("the ascii body has 2 points, POINTS says 3"));
  // PCL splits at spaces, tabs and carriage returns only: it would skip this line.
  write(header() + "0 0 1\n1\v0\v1\n0 1 1\n");
  EXPECT_THAT(error(), HasSubstr(":13:1: error: 1 values, the fields take 3"));
  write(header() + "0 0 1\n1\v 0 1\n0 1 1\n");
  EXPECT_THAT(error(), HasSubstr(":13:1: error: '1\\x0b' is not a number"));
}

TEST_F(PcdFiles, AnUnknownDataKindOrHeaderLineIsRefused) {
  write(header("1 1 1", 3, "foo") + kThreePoints);
  EXPECT_THAT(error(), HasSubstr("DATA must be ascii, binary or binary_compressed"));
  write(
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOLOUR red\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA "
      "ascii\n" +
      std::string(kThreePoints));
  EXPECT_THAT(error(), HasSubstr(":4:1: error: unknown header line 'COLOUR'"));
}

TEST_F(PcdFiles, ASizeTooLargeForMemoryIsRefusedBeforeAnythingIsAllocated) {
  write(
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 65536\nHEIGHT 65536\nPOINTS 4294967296\nDATA "
      "binary\n");
  EXPECT_THAT(error(), HasSubstr(":6:1: error: POINTS must be within 1..33554432"));
}

}  // namespace
}  // namespace scenekb::perception
