// The observation stream: every kind of line read, every malformed one reported with its
// line and skipped, and the lines after it still read.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include "scenekb/kb/observation_stream.h"

namespace scenekb::kb {
namespace {

using ::testing::HasSubstr;

// The errors of a reading, as (line, column, message).
struct Problem {
  int line = 0;
  int column = 0;
  std::string message;
};

std::vector<StreamEntry> read(const std::string& text, std::vector<Problem>& problems,
                              const StreamOptions& options = {}) {
  std::istringstream in(text);
  rules::Diagnostics diagnostics;
  std::vector<StreamEntry> entries = read_observations(in, diagnostics, options);
  for (const rules::Diagnostic& d : diagnostics.all()) {
    EXPECT_EQ(d.severity, rules::Severity::kError);
    EXPECT_EQ(d.location.file, options.file);
    problems.push_back({d.location.line, d.location.column, d.message});
  }
  return entries;
}

TEST(ObservationStream, ReadsEveryKindOfObservation) {
  std::vector<Problem> problems;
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
  std::vector<Problem> problems;
  const std::string ok = R"({"t": 1.0, "tick": {}})";
  const auto entries = read(
      ok + "\n" +
          R"({"t": 1.1, "tick": {}} trailing)"
          "\n" +
          R"({"t": 1.2, "recognition": {"source": "linemod", "type": "cube", "position": [0, 0], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.9}})"
          "\n" +
          R"({"t": 1.3, "segment": {"centroid": [0, 0, 0], "orientation": [1, 0, 0, 0], "extents": [0.05, -0.05, 0.05], "points": 10, "hsv": [0, 0, 0]}})"
          "\n" +
          R"({"t": 1.4, "recognition": {"source": "linemod", "type": "cube", "type": "cylinder", "position": [0, 0, 0], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.9}})"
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
      "the key \"type\" is given twice",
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

TEST(ObservationStream, AnySourceIsAcceptedUnlessTheReaderIsToldWhich) {
  const std::string yolo =
      R"({"t": 0, "recognition": {"source": "yolo", "type": "cube", "position": [0, 0, 0], "orientation": [1, 0, 0, 0], "extents": [1, 1, 1], "similarity": 1}})";
  std::vector<Problem> problems;
  EXPECT_EQ(read(yolo, problems).size(), 1U);
  EXPECT_TRUE(problems.empty());
  StreamOptions options;
  options.sources = {"linemod", "linemod_hs"};
  options.file = "seen.jsonl";
  EXPECT_TRUE(read(yolo, problems, options).empty());
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_THAT(problems[0].message, HasSubstr("unknown recognition source \"yolo\""));
}

TEST(ObservationStream, ALineLongerThanTheLimitIsReportedAndSkippedUnread) {
  StreamOptions options;
  options.max_line_bytes = 64;
  const std::string tick = R"({"t": 1.0, "tick": {}})";
  std::vector<Problem> problems;
  const auto entries = read(tick + "\n" + std::string(10000, ' ') + "{}\n" + tick + "\n" +
                                std::string(200, 'x'),  // the last line has no newline
                            problems, options);
  ASSERT_EQ(entries.size(), 2U);
  EXPECT_EQ(entries[1].line, 3);
  ASSERT_EQ(problems.size(), 2U);
  EXPECT_EQ(problems[0].line, 2);
  EXPECT_EQ(problems[1].line, 4);
  EXPECT_THAT(problems[0].message, HasSubstr("longer than the limit of 64 bytes"));
}

// Every field, numbers a decimal printout would round (thirds, 0.1, the least normal and
// subnormal doubles, the largest), each kind of observation, with and without optional
// fields: written, then read, gives the observation back bit for bit.
TEST(ObservationStream, WhatIsWrittenReadsBackAsTheSameObservation) {
  const double awkward[] = {1.0 / 3,           0.1, -2.5e-308, 5e-324, 1.7976931348623157e308, -0.0,
                            12345.678901234567};
  std::vector<Observation> originals;
  CameraPose c;
  c.position = {awkward[0], awkward[1], awkward[6]};
  c.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(awkward[0], Eigen::Vector3d(1, 2, 3).normalized()));
  originals.push_back({awkward[1], c});
  c.horizontal_fov_deg = 57.000000000000014;
  c.vertical_fov_deg = 1.0 / 7;
  originals.push_back({awkward[1], c});
  Recognition r;
  r.source = "a source with spaces, \"quotes\" and \u00e9";
  r.type = "cube";
  r.color = "red";
  r.size = "unknown";
  r.shape = "box";
  r.position = {awkward[2], awkward[3], awkward[4]};
  r.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()));
  r.extents = {0, awkward[0], 5e-324};
  r.similarity = 1.0 / 3;
  originals.push_back({1.0, r});
  r.similarity = 1;
  originals.push_back({1.0, r});
  Segment g;
  g.centroid = {awkward[5], awkward[6], awkward[1]};
  g.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(-0.7, Eigen::Vector3d(0, 1, 1).normalized()));
  g.extents = {0.05, 0.051, 1e-9};
  g.points = 1'000'000'000'000'000L;
  g.hsv = {359.99999999999994, 0.5, 1.0 / 3};
  originals.push_back({2.0, g});
  g.source = "segmentation";
  g.points = 1;
  originals.push_back({2.0, g});
  originals.push_back({1e300, Tick{}});

  std::string text;
  for (const Observation& o : originals) text += write_observation(o) + "\n";
  std::vector<Problem> problems;
  const auto entries = read(text, problems);
  ASSERT_TRUE(problems.empty()) << problems.front().message;
  ASSERT_EQ(entries.size(), originals.size());
  for (std::size_t i = 0; i < originals.size(); ++i) {
    SCOPED_TRACE(write_observation(originals[i]));
    const Observation& a = originals[i];
    const Observation& b = entries[i].observation;
    EXPECT_EQ(std::signbit(a.t), std::signbit(b.t));
    EXPECT_EQ(a.t, b.t);
    ASSERT_EQ(a.what.index(), b.what.index());
    // Written again, the same line: every field is the same, to the bit.
    EXPECT_EQ(write_observation(a), write_observation(b));
    if (const auto* x = std::get_if<Segment>(&a.what)) {
      const auto& y = std::get<Segment>(b.what);
      EXPECT_EQ(x->source, y.source);
      EXPECT_EQ(x->centroid, y.centroid);
      EXPECT_TRUE(std::signbit(x->centroid.x()) && std::signbit(y.centroid.x()));
      EXPECT_EQ(x->orientation.coeffs(), y.orientation.coeffs());
      EXPECT_EQ(x->points, y.points);
    }
    if (const auto* x = std::get_if<Recognition>(&a.what)) {
      const auto& y = std::get<Recognition>(b.what);
      EXPECT_EQ(x->source, y.source);
      EXPECT_EQ(x->shape, y.shape);
      EXPECT_EQ(x->position, y.position);
      EXPECT_EQ(x->orientation.coeffs(), y.orientation.coeffs());
      EXPECT_EQ(x->extents, y.extents);
      EXPECT_EQ(x->similarity, y.similarity);
    }
    if (const auto* x = std::get_if<CameraPose>(&a.what)) {
      const auto& y = std::get<CameraPose>(b.what);
      EXPECT_EQ(x->position, y.position);
      EXPECT_EQ(x->horizontal_fov_deg, y.horizontal_fov_deg);
      EXPECT_EQ(x->vertical_fov_deg, y.vertical_fov_deg);
    }
  }
}

// Random doubles (any finite bit pattern), unit quaternions, text of every kind of character
// (quotes, backslashes, control characters, multibyte UTF-8), each kind of observation with
// and without its optional fields.
class RandomObservations {
 public:
  explicit RandomObservations(std::uint64_t seed) : rng_(seed) {}

  Observation next(double t) {
    Observation o;
    o.t = t;
    switch (rng_() % 4) {
      case 0: {
        CameraPose c;
        c.position = vector();
        c.orientation = unit_quaternion();
        if (rng_() % 2 == 0) {
          c.horizontal_fov_deg = std::uniform_real_distribution<>(1e-9, 179.999)(rng_);
          c.vertical_fov_deg = std::uniform_real_distribution<>(1e-9, 179.999)(rng_);
        }
        o.what = c;
        break;
      }
      case 1: {
        Recognition r;
        r.source = word();
        r.type = word();
        r.color = word();
        r.size = word();
        r.shape = word();
        r.position = vector();
        r.orientation = unit_quaternion();
        r.extents = vector().cwiseAbs();
        r.similarity = std::uniform_real_distribution<>(0, 1)(rng_);
        o.what = r;
        break;
      }
      case 2: {
        Segment s;
        if (rng_() % 2 == 0) s.source = word();
        s.centroid = vector();
        s.orientation = unit_quaternion();
        s.extents = vector().cwiseAbs();
        s.points = 1 + static_cast<long>(rng_() % 1'000'000'000'000'000ULL);
        s.hsv = {std::uniform_real_distribution<>(0, 360)(rng_),
                 std::uniform_real_distribution<>(0, 1)(rng_),
                 std::uniform_real_distribution<>(0, 1)(rng_)};
        o.what = s;
        break;
      }
      default:
        o.what = Tick{};
    }
    return o;
  }

 private:
  double any_double() {
    for (;;) {
      const std::uint64_t bits = rng_();
      double d = 0;
      std::memcpy(&d, &bits, sizeof d);
      if (std::isfinite(d)) return d;
    }
  }
  Eigen::Vector3d vector() { return {any_double(), any_double(), any_double()}; }
  Eigen::Quaterniond unit_quaternion() {
    std::normal_distribution<> n;
    return Eigen::Quaterniond(n(rng_), n(rng_), n(rng_), n(rng_)).normalized();
  }
  std::string word() {
    static const char* const kPieces[] = {"a",
                                          "Z",
                                          "0",
                                          " ",
                                          "\"",
                                          "\\",
                                          "\t",
                                          "\n",
                                          "\x01",
                                          "\x7f",
                                          "\xc3\xa9",
                                          "\xe2\x82\xac",
                                          "\xf0\x9f\x98\x80"};
    std::string w;
    const int n = 1 + static_cast<int>(rng_() % 8);
    for (int i = 0; i < n; ++i) w += kPieces[rng_() % std::size(kPieces)];
    return w;
  }
  std::mt19937_64 rng_;
};

TEST(ObservationStream, GeneratedObservationsWrittenAndReadBackAreTheSame) {
  RandomObservations generate(7);
  std::vector<Observation> originals;
  std::string text;
  for (int i = 0; i < 3000; ++i) {
    originals.push_back(generate.next(0.5 * i));
    text += write_observation(originals.back()) + "\n";
  }
  std::vector<Problem> problems;
  const auto entries = read(text, problems);
  ASSERT_TRUE(problems.empty()) << problems.front().line << ": " << problems.front().message;
  ASSERT_EQ(entries.size(), originals.size());
  for (std::size_t i = 0; i < originals.size(); ++i) {
    const Observation& a = originals[i];
    const Observation& b = entries[i].observation;
    ASSERT_EQ(a.what.index(), b.what.index()) << i;
    ASSERT_EQ(write_observation(a), write_observation(b)) << i;
    if (const auto* x = std::get_if<Recognition>(&a.what)) {
      const auto& y = std::get<Recognition>(b.what);
      ASSERT_EQ(x->orientation.coeffs(), y.orientation.coeffs()) << i;
      ASSERT_EQ(x->source, y.source) << i;
    }
  }
}

TEST(ObservationStream, WhatAStreamCannotCarryIsNotWritten) {
  Recognition r;
  r.source = "linemod";
  r.type = "cube";
  r.similarity = 0.9;
  EXPECT_NO_THROW((void)write_observation({0, r}));
  Recognition bad = r;
  bad.position.x() = std::nan("");
  EXPECT_THROW((void)write_observation({0, bad}), std::invalid_argument);
  bad = r;
  bad.color = "";
  EXPECT_THROW((void)write_observation({0, bad}), std::invalid_argument);
  bad = r;
  bad.type = "\xff\xfe";  // not UTF-8
  EXPECT_THAT(
      [&] {
        (void)write_observation({0, bad});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("UTF-8")));
  bad = r;
  bad.similarity = 1.5;
  EXPECT_THROW((void)write_observation({0, bad}), std::invalid_argument);
  CameraPose c;
  c.horizontal_fov_deg = 60;  // and no vertical one
  EXPECT_THROW((void)write_observation({0, c}), std::invalid_argument);
  EXPECT_THROW((void)write_observation({std::numeric_limits<double>::infinity(), Tick{}}),
               std::invalid_argument);
  Segment g;
  g.points = 10;
  g.hsv = {400, 2, -1};  // hue in degrees, saturation and value 0..1
  EXPECT_THAT(
      [&] {
        (void)write_observation({0, g});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("hsv")));
}

}  // namespace
}  // namespace scenekb::kb
