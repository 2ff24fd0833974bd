// What a rule file declares to the world model: the relations it exports (a user's own among
// them, reported as the built-in ones are) and the events it needs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "scenekb/kb/world_model.h"
#include "tabletop_test_support.h"

namespace scenekb::kb {
namespace {

using test::looking_at;
using test::relation_words;
using test::Words;

// `clear` is the included file's rule (not exported there), `level` the user's own.
TEST(WorldModelExports, AUsersRelationNamedUnderExportIsReported) {
  const std::filesystem::path mine = std::filesystem::temp_directory_path() /
                                     ("scenekb_exports_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(mine) << "version: 1\ninclude: " << SCENEKB_TABLETOP_RULES << R"(
export: [clear, level]
rules:
  level:
    when:
      - in_scene(?o)
      - on(?o, _)
    then: level(?o, 1)
)";
  WorldModel model(mine.string());
  std::filesystem::remove(mine);
  EXPECT_THAT(model.exported(), ::testing::ElementsAre("on", "onTable", "near", "clear", "level"));
  CameraPose c;
  c.position = {0, -0.6, 0.5};
  c.orientation = looking_at(c.position, {0, 0, 0});
  model.observe(Observation{0, c});
  for (int level = 0; level < 2; ++level) {
    Recognition r;
    r.source = "test";
    r.type = "cube";
    r.position = {0, 0, 0.025 + 0.05 * level};
    r.extents = {0.05, 0.05, 0.05};
    r.similarity = 1;
    model.observe(Observation{0.1, r});
  }
  EXPECT_THAT(relation_words(model),
              ::testing::ElementsAre(Words{"clear", "obj2"}, Words{"level", "obj2", "1"},
                                     Words{"on", "obj2", "obj1"}, Words{"onTable", "obj1"}));
  EXPECT_THAT(model.to_json(), ::testing::HasSubstr(R"({"name":"level","args":["obj2",1]})"));
}

TEST(WorldModelExports, ExportingWhatNoRuleDerivesOrAnEventIsALocatedError) {
  const std::filesystem::path mine =
      std::filesystem::temp_directory_path() /
      ("scenekb_bad_exports_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(mine) << "version: 1\ninclude: " << SCENEKB_TABLETOP_RULES
                      << "\nexport: [clera, tick]\n";
  EXPECT_THAT([&] { WorldModel model(mine.string()); },
              ::testing::ThrowsMessage<RuleFileError>(::testing::AllOf(
                  ::testing::HasSubstr(":3:10: error: cannot export 'clera'"),
                  ::testing::HasSubstr(":3:17: error: cannot export the event 'tick'"))));
  std::filesystem::remove(mine);
}

TEST(WorldModelRules, AFileWithoutTheEventsItNeedsIsRefusedWithTheReason) {
  EXPECT_THROW(WorldModel(SCENEKB_SOURCE_DIR "/tests/rules/clock/rules.yaml"), RuleFileError);
  try {
    WorldModel m(SCENEKB_SOURCE_DIR "/tests/rules/clock/rules.yaml");
  } catch (const RuleFileError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("needs the event 'recognition' with 15"));
  }
}

}  // namespace
}  // namespace scenekb::kb
