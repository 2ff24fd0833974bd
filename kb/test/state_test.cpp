// The KB's state for planners: JSON written and read back exactly, errors that say where,
// PDDL and ASP exports as expected, and the ASP export planned by clingo.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "planning/clingo_plan.h"
#include "scenekb/kb/state.h"
#include "scenekb/kb/world_model.h"
#include "tabletop_test_support.h"

namespace scenekb::kb {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Compares `text` with the expected file; SCENEKB_UPDATE_GOLDEN=1 rewrites the file.
void expect_file(const std::string& text, const std::string& name) {
  const std::filesystem::path file = std::filesystem::path(SCENEKB_STATE_EXPECTED) / name;
  if (std::getenv("SCENEKB_UPDATE_GOLDEN") != nullptr) std::ofstream(file) << text;
  EXPECT_EQ(text, read(file)) << "differs from " << file
                              << " (SCENEKB_UPDATE_GOLDEN=1 rewrites it)";
}

class StateTest : public ::testing::Test {
 protected:
  WorldModel model{SCENEKB_TABLETOP_RULES};
  double t = 0;
  void SetUp() override { model.observe(Observation{t, test::camera_at_the_table()}); }
  void see(const char* color, double x, double y, double z = 0.025) {
    model.observe(Observation{t, test::small_cube(color, x, y, z)});
  }
  // A red block on a green one, a blue one beside them, a yellow one in the gripper.
  void scene() {
    see("green", 0, 0);
    see("red", 0.002, 0, 0.075);
    see("blue", 0.1, 0, 0.025);
    see("yellow", -0.1, 0.05, 0.025);
    t += 0.1;
    model.observe(Observation{t, Tick{}});
    model.act({t += 0.1, Pick{"obj4"}});
  }
};

TEST_F(StateTest, TheStateReadsBackExactlyFromItsJson) {
  scene();
  const SceneState s = model.state();
  ASSERT_EQ(s.objects.size(), 4U);
  EXPECT_EQ(s.blocks.holding, std::vector<std::string>{"obj4"});
  EXPECT_FALSE(s.blocks.handempty);
  EXPECT_EQ(s.blocks.clear, (std::vector<std::string>{"obj2", "obj3"}));
  const SceneState back = parse_state(to_json_text(s));
  EXPECT_TRUE(back == s);
  EXPECT_EQ(to_json_text(back), to_json_text(s));
  EXPECT_EQ(model.to_json(), to_json_text(s));
}

TEST(State, RandomStatesRoundTripThroughJson) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> any(-1e3, 1e3);
  for (int trial = 0; trial < 200; ++trial) {
    SceneState s;
    if (trial % 3 != 0) s.t = any(rng);
    for (int i = 0; i < trial % 5; ++i) {
      ObjectState o;
      o.id = "obj" + std::to_string(i);
      o.type = i % 2 == 0 ? "cube" : "";
      o.color = "x\"y\\" + std::to_string(i);  // quotes and backslashes survive
      o.position = {any(rng), any(rng), any(rng) * 1e-9};
      o.orientation = Eigen::Quaterniond(any(rng), any(rng), any(rng), 1);
      o.extents = {any(rng), 0, 5e-324};
      o.confidence = any(rng);
      if (i % 2 == 1) o.last_seen = any(rng);
      o.in_scene = i % 2 == 0;
      o.in_view = i % 3 == 0;
      s.objects.push_back(o);
      s.relations.push_back(
          {"near",
           {engine::Constant::symbol(o.id), engine::Constant(i), engine::Constant(any(rng))}});
      s.blocks.clear.push_back(o.id);
    }
    s.blocks.handempty = trial % 2 == 0;
    const SceneState back = parse_state(to_json_text(s));
    ASSERT_TRUE(back == s) << to_json_text(s) << "\n" << to_json_text(back);
  }
}

TEST(State, ADocumentThatIsNotAStateSaysWhere) {
  EXPECT_THAT(
      [] { (void)parse_state("{\n  \"schema\": \"scenekb.state\",\n  \"version\": ]", "s.json"); },
      ::testing::ThrowsMessage<StateFormatError>(::testing::HasSubstr("s.json:3:")));
  EXPECT_THAT([] { (void)parse_state(R"({"schema": "scenekb.state", "version": 2})"); },
              ::testing::ThrowsMessage<StateFormatError>(::testing::HasSubstr("version 2")));
  EXPECT_THAT([] { (void)parse_state(R"({"schema": "other", "version": 1})"); },
              ::testing::ThrowsMessage<StateFormatError>(::testing::HasSubstr("$.schema")));
  const std::string bad_position =
      R"({"schema": "scenekb.state", "version": 1, "t": null, "objects": [{"id": "a", "type": "cube",
      "color": "red", "size": "small", "position": [0, 1], "orientation": [1, 0, 0, 0],
      "extents": [0, 0, 0], "confidence": 1, "last_seen": null, "in_scene": true,
      "in_view": true}], "relations": [], "blocks": {"clear": [], "holding": [],
      "handempty": true, "unsupported": []}})";
  EXPECT_THAT([&] { (void)parse_state(bad_position); },
              ::testing::ThrowsMessage<StateFormatError>(
                  ::testing::HasSubstr("$.objects[0].position: expected 3 numbers")));
  std::string zero = bad_position;
  zero.replace(zero.find("[0, 1]"), 6, "[0, 1, 2]");
  zero.replace(zero.find("[1, 0, 0, 0]"), 12, "[0, 0, 0, 0]");
  EXPECT_THAT([&] { (void)parse_state(zero); },
              ::testing::ThrowsMessage<StateFormatError>(::testing::HasSubstr("zero length")));
}

// The schema in docs/ and the writer agree, both ways: every field the schema requires is
// written, and every field written is in the schema.
TEST_F(StateTest, TheDocumentedSchemaNamesExactlyTheFieldsWritten) {
  scene();
  const nlohmann::json schema = nlohmann::json::parse(read(SCENEKB_STATE_SCHEMA));
  const nlohmann::json doc = nlohmann::json::parse(model.to_json());
  const auto keys = [](const nlohmann::json& object) {
    std::set<std::string> out;
    for (const auto& [k, v] : object.items()) out.insert(k);
    return out;
  };
  const auto required = [](const nlohmann::json& s) {
    return s["required"].get<std::set<std::string>>();
  };
  EXPECT_EQ(keys(doc), required(schema));
  EXPECT_EQ(keys(schema["properties"]), required(schema));
  EXPECT_EQ(keys(doc["objects"][0]), required(schema["$defs"]["object"]));
  EXPECT_EQ(keys(schema["$defs"]["object"]["properties"]), required(schema["$defs"]["object"]));
  EXPECT_EQ(keys(doc["relations"][0]), required(schema["$defs"]["relation"]));
  EXPECT_EQ(keys(doc["blocks"]), required(schema["properties"]["blocks"]));
  EXPECT_EQ(schema["properties"]["version"]["const"], SceneState::kVersion);
}

TEST_F(StateTest, ThePddlProblemIsTheBlocksWorldsWithTheKBsIds) {
  scene();
  expect_file(to_pddl(model.state(), {"scene", "blocksworld", "(and (on obj3 obj1))"}),
              "scene.pddl");
  SceneState odd = model.state();
  odd.objects[0].id = "9lives";
  EXPECT_THROW((void)to_pddl(odd), std::invalid_argument);
}

TEST_F(StateTest, TheAspFactsAreTheNamedPredicates) {
  scene();
  expect_file(to_asp(model.state()), "scene.lp");
}

TEST(State, AspQuotesWhatWouldNotReadBackAndRefusesWhatCannotBeWritten) {
  SceneState s;
  ObjectState o;
  o.id = "obj1";
  o.type = "not";  // a keyword of the language
  o.color = "Red";
  s.objects.push_back(o);
  EXPECT_EQ(to_asp(s), "object(obj1).\ntype(obj1,\"not\").\ncolor(obj1,\"Red\").\n");
  s.objects[0].color = std::string("a\0b", 3);
  EXPECT_THROW((void)to_asp(s), std::invalid_argument);
}

TEST(State, APddlGoalIsOneBalancedFormula) {
  EXPECT_EQ(pddl_problem_problem({"scene", "blocksworld", "(and (on a b))"}), "");
  EXPECT_NE(pddl_problem_problem({"scene", "blocksworld", "(on a b"}), "");
  EXPECT_NE(pddl_problem_problem({"scene", "blocksworld", ")("}), "");
  EXPECT_NE(pddl_problem_problem({"scene", "blocksworld", "(and) (:init)"}), "");
  EXPECT_NE(pddl_problem_problem({"a b)", "blocksworld", ""}), "");
  EXPECT_THAT(to_pddl(SceneState{}), ::testing::HasSubstr("(:goal (and))"));
}

TEST_F(StateTest, ClingoPlansATowerFromTheAspExportAndThePlanBuildsItInTheKB) {
  see("green", 0, 0);
  see("red", 0.002, 0, 0.075);
  see("blue", 0.1, 0, 0.025);
  t += 0.1;
  model.observe(Observation{t, Tick{}});
  const std::string scratch = (std::filesystem::temp_directory_path() /
                               ("scenekb_state_test_" + std::to_string(::getpid()) + ".lp"))
                                  .string();
  planning::Plan plan;
  try {
    plan = planning::plan_with_clingo(SCENEKB_BLOCKSWORLD_LP, to_asp(model.state()),
                                      planning::tower_goal({"red", "green", "blue"}), scratch);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << e.what();
  }
  std::filesystem::remove(scratch);
  ASSERT_TRUE(plan.found) << plan.output;
  // Red off green onto the table, green onto blue, red onto green: six actions, the fewest.
  ASSERT_EQ(plan.steps.size(), 6U) << plan.output;
  EXPECT_THAT(plan.output, ::testing::HasSubstr("act(1,pick(obj2))"));
  EXPECT_THAT(plan.output, ::testing::HasSubstr("act(6,place_on(obj2,obj1))"));
  double x = -0.1;
  for (const planning::Step& s : plan.steps) {
    Action a{t += 0.1, s.what};
    if (auto* table = std::get_if<PlaceOnTable>(&a.what)) {
      table->x = x;
      x -= 0.08;
    }
    model.act(a);
  }
  const std::vector<Relation> r = model.relations();
  const auto holds = [&](const char* a, const char* b) {
    return std::find(r.begin(), r.end(),
                     Relation{"on", {engine::Constant::symbol(a), engine::Constant::symbol(b)}}) !=
           r.end();
  };
  EXPECT_TRUE(holds("obj2", "obj1"));  // red on green
  EXPECT_TRUE(holds("obj1", "obj3"));  // green on blue
}

}  // namespace
}  // namespace scenekb::kb
