// Reading ground atoms from text, and writing them back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenekb/engine/engine.h"

namespace scenekb::engine {
namespace {

using ::testing::HasSubstr;

TEST(AtomText, RoundTripsSymbolsIntegersAndDoubles) {
  Engine engine;
  for (const char* text : {"on(b1, b2)", "pose(b1, 0.1, -2, 0.03)", "flag", "label('a b')", "n(-7)",
                           "x(1e-07)", "big(1.0)", "q('it\\'s')"}) {
    EXPECT_EQ(engine.format(engine.parse_atom(text)), text);
  }
}

TEST(AtomText, IntegersAndDoublesAreDifferentTerms) {
  Engine engine;
  Atom i = engine.parse_atom("n(1)");
  Atom d = engine.parse_atom("n(1.0)");
  EXPECT_TRUE(i.args[0].is_int());
  EXPECT_TRUE(d.args[0].is_float());
  EXPECT_NE(i, d);
}

TEST(AtomText, NegativeZeroIsZero) {
  Engine engine;
  EXPECT_EQ(engine.parse_atom("z(-0.0)"), engine.parse_atom("z(0.0)"));
}

TEST(AtomText, ErrorsGiveTheColumn) {
  Engine engine;
  try {
    engine.parse_atom("on(b1 b2)");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.column(), 7);
    EXPECT_THAT(e.what(), HasSubstr("expected ',' or ')'"));
  }
  EXPECT_THROW(engine.parse_atom("on(?x, b2)"), ParseError);
  EXPECT_THROW(engine.parse_atom("(b1)"), ParseError);
  EXPECT_THROW(engine.parse_atom("on(b1, b2) extra"), ParseError);
  EXPECT_THROW(engine.parse_atom("n(99999999999999999999)"), ParseError);
  EXPECT_THROW(engine.parse_atom("n(1.2.3)"), ParseError);
  EXPECT_THROW(engine.parse_atom("s('open"), ParseError);
}

}  // namespace
}  // namespace scenekb::engine
