// `scenekb replay`: a stream of observations run through rules/tabletop.yaml, one step per
// line, malformed lines reported with their line and skipped.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.h"

namespace scenekb::cli {
namespace {

using ::testing::HasSubstr;

class Replay : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_replay_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
    // A camera looking at the origin; a red cube; a blue one on it; a bad line; ticks.
    std::ofstream(dir_ / "stream.jsonl")
        << R"({"t": 0.0, "camera": {"position": [0.0, -0.6, 0.5], "orientation": [0.4242, -0.9056, 0.0, 0.0]}})"
           "\n"
        << R"({"t": 0.1, "recognition": {"source": "linemod_hs", "type": "cube", "color": "red", "size": "small", "position": [0.0, 0.0, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.97}})"
           "\n"
        << R"({"t": 0.2, "recognition": {"source": "linemod_hs", "type": "cube", "color": "blue", "size": "small", "position": [0.004, 0.0, 0.075], "orientation": [1, 0, 0, 0], "extents": [0.05, -0.05, 0.05], "similarity": 0.98}})"
           "\n"
        << R"({"t": 0.3, "recognition": {"source": "linemod_hs", "type": "cube", "color": "blue", "size": "small", "position": [0.004, 0.0, 0.075], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.98}})"
           "\n"
        << R"({"t": 0.4, "tick": {}})"
           "\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  int run_replay(std::vector<std::string> extra, std::string& out, std::string& err) {
    std::vector<std::string> args = {"replay", "--rules", SCENEKB_TABLETOP_RULES,
                                     (dir_ / "stream.jsonl").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::ostringstream o;
    std::ostringstream e;
    const int status = run(args, o, e);
    out = o.str();
    err = e.str();
    return status;
  }

  std::filesystem::path dir_;
};

TEST_F(Replay, PrintsEachStepsChangesAndTheKBAndSkipsAMalformedLine) {
  std::string out;
  std::string err;
  EXPECT_EQ(run_replay({}, out, err), 1);  // a line was skipped
  EXPECT_THAT(err, HasSubstr("stream.jsonl:3:1: error: recognition extents cannot be negative "
                             "(line skipped)"));
  EXPECT_THAT(out, HasSubstr("step 2 t=0.1 recognition:"));
  EXPECT_THAT(out, HasSubstr("  +on(obj2, obj1)"));
  EXPECT_THAT(out, HasSubstr("  obj1 cube red small confidence 50.0 in scene, in view"));
  EXPECT_THAT(out, HasSubstr("  relations: on(obj2, obj1) onTable(obj1)"));
  EXPECT_THAT(out, ::testing::Not(HasSubstr("step 3 ")));
}

TEST_F(Replay, JsonGivesOneObjectPerStep) {
  std::string out;
  std::string err;
  run_replay({"--json"}, out, err);
  std::istringstream lines(out);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) ++count;
  EXPECT_EQ(count, 4);  // five lines, one skipped
  EXPECT_THAT(out, HasSubstr(R"({"step":4,"t":0.3,"objects":[{"id":"obj1","type":"cube")"));
  EXPECT_THAT(out, HasSubstr(R"("relations":[["on","obj2","obj1"],["onTable","obj1"]])"));
  EXPECT_THAT(out, HasSubstr(R"j("in":["color(obj2, blue)")j"));
}

TEST_F(Replay, RefusesWhatIsNotABoundedRegularFile) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(run({"replay", "--rules", SCENEKB_TABLETOP_RULES, "/dev/zero"}, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("/dev/zero: error: not a regular file"));
  EXPECT_EQ(run({"replay", "--rules", SCENEKB_TABLETOP_RULES, dir_.string()}, out, err), 1);
  std::string o;
  std::string e;
  EXPECT_EQ(run_replay({"--max-input-bytes", "100"}, o, e), 1);
  EXPECT_THAT(e, HasSubstr("more than --max-input-bytes (100)"));
}

TEST_F(Replay, ExplainsAFactAfterTheStepAsked) {
  std::string out;
  std::string err;
  run_replay({"--explain", "on(obj2, obj1)", "--at", "4"}, out, err);
  EXPECT_THAT(out, HasSubstr("on(obj2, obj1)  [rule on at"));
  std::string bad_out;
  EXPECT_EQ(run_replay({"--explain", "on(obj2", "--at", "4"}, bad_out, err), 2);
  EXPECT_EQ(run_replay({"--explain", "on(obj2, obj1)"}, bad_out, err), 2);  // --at missing
  EXPECT_EQ(run_replay({"--explain", "on(obj2, obj1)", "--at", "3"}, bad_out, err), 1);
  EXPECT_THAT(err, HasSubstr("--at 3: no observation on that line"));
}

}  // namespace
}  // namespace scenekb::cli
