// The observation stream: every kind of line read, every malformed one reported with its
// line and skipped, and the lines after it still read.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "scenekb/kb/observation_stream.h"

namespace scenekb::kb {
namespace {

using ::testing::HasSubstr;

std::vector<StreamEntry> read(const std::string& text, std::vector<StreamProblem>& problems) {
  std::istringstream in(text);
  return read_observations(in, problems);
}

TEST(ObservationStream, ReadsEveryKindOfObservation) {
  std::vector<StreamProblem> problems;
  const auto entries = read(
      R"({"t": 0.0, "camera": {"position": [0.0, -0.6, 0.5], "orientation": [1, 0, 0, 0], "fov_deg": [58, 45]}}
{"t": 0.1, "recognition": {"source": "linemod_hs", "type": "cube", "color": "red", "size": "small", "position": [0.1, 0.0, 0.025], "orientation": [2, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.97, "note": "ignored"}}

{"t": 0.1, "segment": {"centroid": [0.1, 0.0, 0.02], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.04], "points": 812, "hsv": [0, 0.9, 0.8]}}
{"t": 0.2, "tick": {}}
)",
      problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(entries.size(), 4U);
  const auto& camera = std::get<CameraPose>(entries[0].observation.what);
  EXPECT_EQ(camera.position.y(), -0.6);
  EXPECT_EQ(camera.horizontal_fov_deg, 58);
  const auto& r = std::get<Recognition>(entries[1].observation.what);
  EXPECT_EQ(r.source, "linemod_hs");
  EXPECT_EQ(r.color, "red");
  EXPECT_EQ(r.shape, "unknown");             // not given
  EXPECT_DOUBLE_EQ(r.orientation.w(), 1.0);  // normalised
  EXPECT_EQ(entries[2].line, 4);             // the blank line counts
  EXPECT_EQ(std::get<Segment>(entries[2].observation.what).points, 812);
  EXPECT_TRUE(std::holds_alternative<Tick>(entries[3].observation.what));
  EXPECT_EQ(entries[3].observation.t, 0.2);
}

TEST(ObservationStream, AMalformedLineIsReportedWithItsLineAndSkipped) {
  std::vector<StreamProblem> problems;
  const std::string ok = R"({"t": 1.0, "tick": {}})";
  const auto entries = read(
      ok + "\n" +
          R"({"t": 1.1, "tick": {}} trailing)"
          "\n" +
          R"({"t": 1.2, "recognition": {"source": "linemod", "type": "cube", "position": [0, 0], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.9}})"
          "\n" +
          R"({"t": 1.3, "segment": {"centroid": [0, 0, 0], "orientation": [1, 0, 0, 0], "extents": [0.05, -0.05, 0.05], "points": 10, "hsv": [0, 0, 0]}})"
          "\n" +
          R"({"t": 1.4, "recognition": {"source": "yolo", "type": "cube", "position": [0, 0, 0], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.9}})"
          "\n" +
          R"({"t": 1.5, "camera": {"position": [0, 0, 0], "orientation": [0, 0, 0, 0]}})"
          "\n" +
          R"({"t": 0.5, "tick": {}})"
          "\n" +
          R"({"tick": {}})"
          "\n" +
          R"({"t": 1.6, "tick": {}, "camera": {}})"
          "\n" +
          R"({"t": 1.7, "recognition": {"source": "linemod", "type": "cube", "position": [0, 0, 1e999], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.9}})"
          "\n" +
          R"({"t": 1.8, "tick": {}})"
          "\n",
      problems);
  ASSERT_EQ(entries.size(), 2U);
  EXPECT_EQ(entries[0].line, 1);
  EXPECT_EQ(entries[1].line, 11);  // read as usual after ten bad lines
  ASSERT_EQ(problems.size(), 9U);
  const char* const expected[] = {
      "not JSON",  // line 2
      "position must be a list of 3 numbers",
      "extents cannot be negative",
      "unknown recognition source \"yolo\"",
      "zero quaternion",
      "t goes backwards",
      "has no \"t\"",
      "more than one observation",
      "not JSON",  // 1e999 is no double
  };
  for (std::size_t i = 0; i < problems.size(); ++i) {
    EXPECT_EQ(problems[i].line, static_cast<int>(i) + 2);
    EXPECT_THAT(problems[i].message, HasSubstr(expected[i])) << "line " << problems[i].line;
  }
  EXPECT_GT(problems[0].column, 1);  // where the parser stopped
}

TEST(ObservationStream, OtherSourcesCanBeAccepted) {
  StreamOptions options;
  options.sources.insert("yolo");
  ObservationReader reader(options);
  std::vector<StreamProblem> problems;
  EXPECT_TRUE(reader.read_line(
      R"({"t": 0, "recognition": {"source": "yolo", "type": "cube", "position": [0, 0, 0], "orientation": [1, 0, 0, 0], "extents": [1, 1, 1], "similarity": 1}})",
      1, problems));
  EXPECT_TRUE(problems.empty());
}

}  // namespace
}  // namespace scenekb::kb
