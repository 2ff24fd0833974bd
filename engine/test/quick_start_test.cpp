// The README's quick-start snippet, kept compiling and true.
#include <gtest/gtest.h>

#include "test_support.h"

namespace scenekb::engine {
namespace {

TEST(QuickStart, TheReadmeExampleDoesWhatItSays) {
  Engine engine;
  engine.add_rule(
      RuleBuilder("covered_by").when("on", {any(), var("B")}).then("covered", {var("B")}));
  engine.add_rule(RuleBuilder("visible_unless_covered")
                      .when("block", {var("B")})
                      .unless("covered", {var("B")})
                      .then("expected_visible", {var("B")}));
  engine.assert_fact(engine.parse_atom("block(b1)"));
  ChangeSet changes = engine.assert_fact(engine.parse_atom("on(b2, b1)"));
  EXPECT_EQ(testing::changes(engine, changes),
            (std::set<std::string>{"+on(b2, b1)", "+covered(b1)", "-expected_visible(b1)"}));
  EXPECT_NE(engine.explain(*engine.find(engine.parse_atom("covered(b1)")))
                .to_string()
                .find("rule covered_by"),
            std::string::npos);
  EXPECT_NE(engine.why_not(engine.parse_atom("expected_visible(b1)"))
                .to_string()
                .find("covered(b1) holds"),
            std::string::npos);
}

}  // namespace
}  // namespace scenekb::engine
