// `scenekb replay`: a stream of observations run through rules/tabletop.yaml, one step per
// line, malformed lines reported with their line and skipped.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "cli.h"

namespace scenekb::cli {
namespace {

using ::testing::HasSubstr;

class Replay : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_replay_" + std::to_string(::getpid()) + "_" +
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
  EXPECT_THAT(
      out,
      HasSubstr(
          R"("relations":[{"name":"on","args":["obj2","obj1"]},{"name":"onTable","args":["obj1"]}])"));
  EXPECT_THAT(out, HasSubstr(R"j("in":["clear(obj2)","color(obj2, blue)")j"));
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

TEST_F(Replay, SaysWhyAFactDoesNotHoldAfterTheStepAsked) {
  std::string out;
  std::string err;
  // At line 4 obj2 stands on obj1: obj1 is not on obj2.
  run_replay({"--why-not", "on(obj1, obj2)", "--at", "4"}, out, err);  // (the stream skips a line)
  EXPECT_THAT(out, HasSubstr("on(obj1, obj2) does not hold"));
  EXPECT_THAT(out, HasSubstr("no fact matches rests_on(obj1, obj2)"));
  EXPECT_THAT(out, HasSubstr("fails: onTable(obj1) holds"));
  std::string json;
  run_replay({"--why-not", "on(obj1, obj2)", "--at", "4", "--json"}, json, err);
  EXPECT_THAT(json, HasSubstr(R"("why_not":"on(obj1, obj2) does not hold)"));
  std::string bad;
  EXPECT_EQ(run_replay({"--why-not", "on(obj1, obj2)"}, bad, err), 2);  // --at missing
  EXPECT_EQ(run_replay({"--why-not", "onn(obj1, obj2)", "--at", "4"}, bad, err), 2);
}

TEST_F(Replay, ShowsWhatHappenedToAnObject) {
  std::string out;
  std::string err;
  run_replay({"--history", "obj1"}, out, err);
  // Made at line 2 (the last alternative: a new object), and so expected from then on: the
  // change restarts its clock in the same step. Covered at line 4: nothing more.
  EXPECT_THAT(out, HasSubstr("history of obj1: 2 updates\n"
                             "update recognised, else 3 (at "));
  EXPECT_THAT(out, HasSubstr("  did +pose(obj1, 0.0, 0.0, 0.025, "));
  EXPECT_THAT(out, HasSubstr("update expected_again_restarts_the_clock (at "));
  EXPECT_THAT(out, HasSubstr("on +expected(obj1) at t=0.1\n"));
  EXPECT_THAT(out, HasSubstr("  did +last_seen(obj1, 0.1)\n"));
  std::string at_out;
  run_replay({"--history", "obj2", "--at", "2", "--json"}, at_out, err);
  EXPECT_THAT(at_out, HasSubstr(R"("history":[])"));  // obj2 did not exist yet
  std::string bad;
  EXPECT_EQ(run_replay({"--at", "2"}, bad, err), 2);
  EXPECT_THAT(err, HasSubstr("--at needs --explain, --why-not or --history"));
}

// Every kind of malformed line, between good ones: each reported with its line and skipped,
// and the KB at the end is the KB of the good lines alone.
TEST_F(Replay, MalformedLinesOfEveryKindAreReportedAndLoseNothing) {
  std::ifstream good_in(dir_ / "stream.jsonl");
  std::vector<std::string> good;
  for (std::string line; std::getline(good_in, line);) good.push_back(line);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"({"t": 0.2, "recognition": {"source": "linemod_hs", "type": "cube", "position": [0.1, 0, 0.025], "orientation": [1, 0, 0, 0], "similarity": 0.97}})",
       "has no \"extents\""},
      {R"({"t": 0.2, "recognition": {"source": "linemod_hs", "type": "cube", "position": [NaN, 0, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.97}})",
       "not JSON"},
      {R"({"t": 0.2, "recognition": {"source": "linemod_hs", "type": "cube", "position": [1e999, 0, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.97}})",
       "not JSON"},
      {R"({"t": 0.2, "segment": {"centroid": [0, 0, 0.02], "orientation": [1, 0, 0, 0], "extents": [0.05, -0.05, 0.05], "points": 700, "hsv": [0, 0, 0]}})",
       "extents cannot be negative"},
      {R"({"t": 0.2, "recognition": {"source": "linemod_hs", "type": "cube", "type": "cone", "position": [0.1, 0, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.97}})",
       "the key \"type\" is given twice"},
      {R"({"t": 0.2, "recognition": {"source": "", "type": "cube", "position": [0.1, 0, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.97}})",
       "\"source\" must be a non-empty string"},
      {R"({"t": 0.05, "tick": {}})", "t goes backwards"},
      {R"({"t": 0.2, "lidar": {"points": 3}})", "no observation: expected one of"},
      {R"({"t": 0.2, "camera": {"position": [0, -0.6, 0.5], "orientation": [0, 0, 0, 0]}})",
       "zero quaternion"},
  };
  // Good lines 1-3, then every bad one, then the rest of the good ones.
  std::ofstream mixed(dir_ / "mixed.jsonl");
  for (std::size_t i = 0; i < 3; ++i) mixed << good[i] << "\n";
  for (const auto& [line, message] : bad) mixed << line << "\n";
  for (std::size_t i = 3; i < good.size(); ++i) mixed << good[i] << "\n";
  mixed.close();
  std::ostringstream good_out;
  std::ostringstream good_err;
  run({"replay", "--rules", SCENEKB_TABLETOP_RULES, (dir_ / "stream.jsonl").string(), "--json"},
      good_out, good_err);
  std::ostringstream mixed_out;
  std::ostringstream mixed_err;
  EXPECT_EQ(
      run({"replay", "--rules", SCENEKB_TABLETOP_RULES, (dir_ / "mixed.jsonl").string(), "--json"},
          mixed_out, mixed_err),
      1);
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_THAT(mixed_err.str(), HasSubstr("mixed.jsonl:" + std::to_string(4 + i) + ":"))
        << bad[i].second;
    EXPECT_THAT(mixed_err.str(), HasSubstr(bad[i].second));
  }
  // The last step's KB, without its step number: the same objects and relations.
  const auto last_kb = [](const std::string& text) {
    const std::string last = text.substr(text.rfind("{\"step\""));
    return last.substr(last.find("\"objects\""), last.find("\"in\"") - last.find("\"objects\""));
  };
  ASSERT_FALSE(good_out.str().empty());
  EXPECT_EQ(last_kb(mixed_out.str()), last_kb(good_out.str()));
  EXPECT_THAT(last_kb(good_out.str()), HasSubstr(R"({"name":"on","args":["obj2","obj1"]})"));
}

// A stream of many blocks, placed, seen by segments and recognitions, some taken away: every
// kind of change a step can make.
std::string busy_stream(int blocks) {
  std::ostringstream s;
  s << R"({"t": 0.0, "camera": {"position": [0.0, -0.6, 0.5], "orientation": [0.4242, -0.9056, 0.0, 0.0]}})"
    << "\n";
  double t = 0;
  for (int frame = 0; frame < 40; ++frame) {
    t += 0.1;
    for (int b = 0; b < blocks; ++b) {
      if (frame > 10 && b % 3 == 0) continue;   // taken away: unseen, it leaves
      const int row = b / 10, column = b % 10;  // rows of ten
      const double x = -0.3 + 0.6 * column / 9.0, y = -0.2 + 0.1 * row;
      if ((frame + b) % 2 == 0)
        s << R"({"t": )" << t << R"(, "segment": {"centroid": [)" << x << ", " << y
          << R"(, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "points": 500, "hsv": [0, 0.5, 0.5]}})"
          << "\n";
      if (frame % 3 == b % 3 && b % 5 != 4)  // some are never recognised: unknown objects
        s << R"({"t": )" << t
          << R"(, "recognition": {"source": "linemod_hs", "type": "cube", "color": ")"
          << (b % 2 == 0 ? "red" : "blue") << R"(", "position": [)" << x << ", " << y
          << R"(, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 0.97}})"
          << "\n";
    }
    s << R"({"t": )" << t << R"(, "tick": {}})"
      << "\n";
  }
  return s.str();
}

// The whole state rebuilt from the --changes lines, step by step, is the state the default
// lines print at every step.
TEST_F(Replay, ChangeLinesRebuildTheWholeStateAtEveryStep) {
  std::ofstream(dir_ / "busy.jsonl") << busy_stream(30);
  const std::string busy = (dir_ / "busy.jsonl").string();
  std::ostringstream full, changes, err;
  ASSERT_EQ(run({"replay", "--rules", SCENEKB_TABLETOP_RULES, busy, "--json"}, full, err), 0)
      << err.str();
  ASSERT_EQ(
      run({"replay", "--rules", SCENEKB_TABLETOP_RULES, busy, "--json", "--changes"}, changes, err),
      0);
  std::istringstream full_lines(full.str()), change_lines(changes.str());
  std::map<std::string, nlohmann::json> objects;
  std::set<std::string> relations;
  std::string a, b;
  int steps = 0, removed = 0, relations_out = 0;
  while (std::getline(full_lines, a)) {
    ASSERT_TRUE(std::getline(change_lines, b));
    const nlohmann::json whole = nlohmann::json::parse(a), change = nlohmann::json::parse(b);
    ASSERT_EQ(whole["step"], change["step"]);
    for (const auto& o : change["objects"]) objects[o["id"].get<std::string>()] = o;
    for (const auto& id : change["removed"]) objects.erase(id.get<std::string>()), ++removed;
    for (const auto& r : change["relations_out"]) relations.erase(r.dump()), ++relations_out;
    for (const auto& r : change["relations_in"]) relations.insert(r.dump());
    nlohmann::json rebuilt_objects = nlohmann::json::array();
    for (const auto& [id, o] : objects) rebuilt_objects.push_back(o);
    ASSERT_EQ(rebuilt_objects, whole["objects"]) << "step " << whole["step"];
    std::set<std::string> expected;
    for (const auto& r : whole["relations"]) expected.insert(r.dump());
    ASSERT_EQ(relations, expected) << "step " << whole["step"];
    EXPECT_EQ(change["in"], whole["in"]);
    ++steps;
  }
  EXPECT_FALSE(std::getline(change_lines, b));
  EXPECT_GT(steps, 500);
  EXPECT_GT(relations_out, 0);  // near and onTable of the blocks taken away went
  EXPECT_GT(objects.size(), 20U);
  EXPECT_GT(removed, 0);  // unknown objects made by segments, resolved by recognitions
}

TEST_F(Replay, ReadsStandardInputForDash) {
  std::ifstream file(dir_ / "stream.jsonl");
  std::istringstream in(std::string(std::istreambuf_iterator<char>(file), {}));
  std::ostringstream out, err;
  EXPECT_EQ(run({"replay", "--rules", SCENEKB_TABLETOP_RULES, "-"}, out, err, nullptr, &in), 1);
  EXPECT_THAT(err.str(), HasSubstr("<stdin>:3:1: error: recognition extents cannot be negative"));
  EXPECT_THAT(out.str(), HasSubstr("  relations: on(obj2, obj1) onTable(obj1)"));
}

TEST_F(Replay, TheEngineLimitsAndALineLimitApply) {
  std::string out, err;
  EXPECT_EQ(run_replay({"--max-facts", "5"}, out, err), 1);
  EXPECT_THAT(err, HasSubstr("max_facts"));
  std::ofstream(dir_ / "long.jsonl") << R"({"t": 0.0, "tick": {}})"
                                     << "\n"
                                     << std::string(5000, ' ') << "{}\n"
                                     << R"({"t": 0.1, "tick": {}})"
                                     << "\n";
  std::ostringstream o, e;
  EXPECT_EQ(run({"replay", "--rules", SCENEKB_TABLETOP_RULES, (dir_ / "long.jsonl").string(),
                 "--max-line-bytes", "1000"},
                o, e),
            1);
  EXPECT_THAT(e.str(),
              HasSubstr("long.jsonl:2:1: error: a line longer than the limit of 1000 bytes"));
  EXPECT_THAT(o.str(), HasSubstr("step 3 t=0.1 tick"));
}

// The fact to explain names a predicate of the rules and has its arguments, or the replay
// does not start.
TEST_F(Replay, AFactToExplainIsCheckedBeforeTheStreamIsRead) {
  for (const char* bad : {"onn(obj2, obj1)", "on(obj2)", "on(?x, obj1)"}) {
    std::string out, err;
    EXPECT_EQ(run_replay({"--explain", bad, "--at", "4"}, out, err), 2) << bad;
    EXPECT_TRUE(out.empty()) << bad;
    EXPECT_THAT(err, HasSubstr("<--explain>:1:")) << bad;
  }
}

// Standard input has no size to check first: every byte counts against --max-input-bytes,
// those of a line too long to keep too, and an endless line ends there.
TEST_F(Replay, TheInputLimitHoldsOnStandardInputWhateverTheLines) {
  for (const std::string& text :
       {std::string(R"({"t": 0.0, "tick": {}})") + "\n" + std::string(100000, ' ') + "\n",
        std::string(1'000'000, 'x')}) {
    std::istringstream in(text);
    std::ostringstream out, err;
    EXPECT_EQ(run({"replay", "--rules", SCENEKB_TABLETOP_RULES, "-", "--max-input-bytes", "1000",
                   "--max-line-bytes", "100"},
                  out, err, nullptr, &in),
              1);
    EXPECT_THAT(err.str(), HasSubstr("more than 1000 bytes: the rest is not read"));
  }
}

// A NUL or another raw control character in a line is refused at its column: nlohmann's
// parser took a NUL for the end of the text and read half a line as the whole.
TEST_F(Replay, ARawControlCharacterInALineIsRefusedAtItsColumn) {
  const std::string line =
      std::string(R"({"t":0.05,"tick":{}})") + '\0' + R"({"t":0.06,"tick":{}})";
  std::ofstream(dir_ / "nul.jsonl", std::ios::binary) << line << "\n";
  std::ostringstream out, err;
  EXPECT_EQ(
      run({"replay", "--rules", SCENEKB_TABLETOP_RULES, (dir_ / "nul.jsonl").string()}, out, err),
      1);
  EXPECT_THAT(err.str(), HasSubstr("nul.jsonl:1:21: error: a control character (0x00)"));
  EXPECT_TRUE(out.str().empty());
}

// Text from the stream never reaches a terminal raw: a key's or a source's escape sequence
// is written escaped in diagnostics and in a history.
TEST_F(Replay, ControlCharactersFromTheStreamArePrintedEscaped) {
  std::ofstream(dir_ / "esc.jsonl")
      << R"({"t": 0.0, "camera": {"position": [0.0, -0.6, 0.5], "orientation": [0.4242, -0.9056, 0.0, 0.0]}})"
      << "\n"
      << R"({"t": 0.1, "tick": {}, "a\u001b[31m": 1, "a\u001b[31m": 2})"
      << "\n"
      << R"({"t": 0.2, "recognition": {"source": "s\u001b[2J", "type": "cube", "position": [0, 0, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 1}})"
      << "\n";
  std::ostringstream out, err;
  EXPECT_EQ(run({"replay", "--rules", SCENEKB_TABLETOP_RULES, (dir_ / "esc.jsonl").string(),
                 "--history", "obj1"},
                out, err),
            1);
  EXPECT_THAT(err.str(), HasSubstr("the key \"a\\x1b[31m\" is given twice"));
  EXPECT_THAT(out.str(), HasSubstr("from s\\x1b[2J"));
  EXPECT_EQ(err.str().find('\x1b'), std::string::npos);
  EXPECT_EQ(out.str().find('\x1b'), std::string::npos);
}

// The objects --changes lists as gone are objects: a user's rule whose facts start with a
// colour does not make the colour an object that went. A segment's unknown object is seen
// once and goes; `seen_color(unknown)` goes with it.
TEST_F(Replay, OnlyObjectsThatWentAreListedAsRemoved) {
  std::ofstream(dir_ / "seen.yaml") << "version: 1\ninclude: " << SCENEKB_TABLETOP_RULES << R"(
rules:
  seen_color:
    when: color(_, ?c)
    then: seen_color(?c)
)";
  {
    std::ofstream stream(dir_ / "goes.jsonl");
    stream
        << R"({"t": 0.0, "camera": {"position": [0.0, -0.6, 0.5], "orientation": [0.4242, -0.9056, 0.0, 0.0]}})"
        << "\n"
        << R"({"t": 0.1, "segment": {"centroid": [0.0, 0.0, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "points": 800, "hsv": [0, 0.9, 0.8]}})"
        << "\n";
    for (int t = 1; t <= 10; ++t)
      stream << R"({"t": )" << t << R"(, "tick": {}})"
             << "\n";
  }
  std::ostringstream out, err;
  ASSERT_EQ(run({"replay", "--rules", (dir_ / "seen.yaml").string(), (dir_ / "goes.jsonl").string(),
                 "--json", "--changes"},
                out, err),
            0)
      << err.str();
  std::istringstream lines(out.str());
  std::vector<std::string> removed;
  bool color_went = false;
  for (std::string l; std::getline(lines, l);) {
    nlohmann::json step = nlohmann::json::parse(l);  // held: the loops read into it
    for (const auto& id : step["removed"]) removed.push_back(id.get<std::string>());
    for (const auto& fact : step["out"]) color_went |= fact == "seen_color(unknown)";
  }
  EXPECT_TRUE(color_went);
  EXPECT_EQ(removed, std::vector<std::string>{"obj1"});
}

TEST_F(Replay, AnEventToExplainOrAMissingStreamIsSaidSo) {
  std::string out, err;
  EXPECT_EQ(run_replay({"--explain", "tick", "--at", "4"}, out, err), 2);
  EXPECT_THAT(err, HasSubstr("'tick' is an event"));
  std::ostringstream o, e;
  EXPECT_EQ(
      run({"replay", "--rules", SCENEKB_TABLETOP_RULES, (dir_ / "none.jsonl").string()}, o, e), 1);
  EXPECT_THAT(e.str(), HasSubstr("none.jsonl: error: no such file"));
}

}  // namespace
}  // namespace scenekb::cli
