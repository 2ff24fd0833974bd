// Rule files and YAML facts files must be text YAML allows: yaml-cpp itself takes any bytes,
// and read a NUL inside quotes as another character (a fuzzer found a fact that did not read
// back as itself). What it would misread is a located error instead.
#include "scenekb/rules/yaml_text.h"

#include <gtest/gtest.h>

#include <string>

#include "scenekb/engine/engine.h"
#include "scenekb/engine/syntax.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::rules {
namespace {

using namespace std::string_literals;

// The one error of `d`, or a failure (and an empty diagnostic) when there is not exactly one.
Diagnostic only_error(const Diagnostics& d) {
  EXPECT_EQ(d.error_count(), 1U);
  if (d.all().size() != 1) {
    ADD_FAILURE() << d.all().size() << " diagnostics";
    return {};
  }
  return d.all().front();
}

std::string fault_at(std::string_view text) {
  const auto f = yaml_text_fault(text);
  return f ? std::to_string(f->line) + ":" + std::to_string(f->column) : "none";
}

TEST(YamlTextTest, ANulByteInAQuotedFactIsAnErrorAtItsLineAndColumn) {
  Diagnostics d;
  const FactsFile facts = parse_facts("f.yaml", "facts:\n  - l(b1, '\0_')\n"s, d);
  const Diagnostic e = only_error(d);
  EXPECT_EQ(e.location.to_string(), "f.yaml:2:12");
  EXPECT_NE(e.message.find("0x00"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("'\\x00'"), std::string::npos) << e.message;
  EXPECT_TRUE(facts.facts.empty());
}

TEST(YamlTextTest, TheEscapeTheErrorSuggestsReadsAsThatCharacter) {
  Diagnostics d;
  FactsFile facts = parse_facts("f.yaml", "facts:\n  - l(b1, '\\x00_')\n", d);
  ASSERT_FALSE(d.has_errors());
  engine::Engine e;
  apply_facts(std::move(facts), e);
  EXPECT_TRUE(e.holds(e.parse_atom("l(b1, '\\x00_')")));
  ASSERT_EQ(e.facts().size(), 1U);
  EXPECT_EQ(e.symbols().name(e.atom(e.facts().front()).args[1].as_symbol()), "\0_"s);
}

TEST(YamlTextTest, EveryControlCharacterButTabLineFeedAndCarriageReturnIsRefused) {
  std::string refused;  // C0 but tab, LF and CR; and DEL
  for (int c = 0x00; c <= 0x08; ++c) refused += static_cast<char>(c);
  refused += "\x0b\x0c";
  for (int c = 0x0e; c <= 0x1f; ++c) refused += static_cast<char>(c);
  refused += '\x7f';
  ASSERT_EQ(refused.size(), 30U);
  for (int c = 0; c < 0x80; ++c) {
    const bool expect_refused = refused.find(static_cast<char>(c)) != std::string::npos;
    Diagnostics d;
    const std::string text = "facts:\n  - l('a" + std::string(1, static_cast<char>(c)) + "')\n";
    EXPECT_EQ(check_yaml_text("f.yaml", text, d), !expect_refused) << "byte " << c;
    EXPECT_EQ(d.has_errors(), expect_refused) << "byte " << c;
  }
}

TEST(YamlTextTest, TheFaultIsTheFirstOffendingByteWhereverItIs) {
  EXPECT_EQ(fault_at("\x01"
                     "abc"s),
            "1:1");                                    // at offset 0
  EXPECT_EQ(fault_at("ab\n\x01"s), "2:1");             // right after a newline, the last byte
  EXPECT_EQ(fault_at("a: 1\r\nb: \x02\r\n"s), "2:4");  // CRLF lines
  EXPECT_EQ(fault_at("a\0b\xff"s), "1:2");             // a control byte before a malformed one
  EXPECT_EQ(fault_at("a\xff"
                     "b\0"s),
            "1:2");                          // and the other way round
  EXPECT_EQ(fault_at("ab\xc3"s), "1:3");     // a sequence cut by the end
  EXPECT_EQ(fault_at("a\xc3\x01"s), "1:2");  // ... or by a control byte
  EXPECT_EQ(fault_at("tab\tcr\rlf\n"s), "none");
}

TEST(YamlTextTest, MultiByteCharactersAndC1ControlsPass) {
  Diagnostics d;
  EXPECT_TRUE(check_yaml_text("f.yaml", "- l('caf\u00e9 \u0085 \u009f \U0001F600')\n", d));
  EXPECT_TRUE(d.empty());
}

TEST(YamlTextTest, ARuleFileThatIsNotUtf8IsAnErrorAtTheMalformedByte) {
  const LoadResult r = load_rule_text(
      "r.yaml", "version: 1\nrules:\n  r1:\n    when: [p(?x)]\n    then: q('a\xff')\n");
  EXPECT_FALSE(r.rules);
  const Diagnostic e = only_error(r.diagnostics);
  EXPECT_EQ(e.location.to_string(), "r.yaml:5:15");
  EXPECT_NE(e.message.find("not UTF-8"), std::string::npos) << e.message;
}

TEST(YamlTextTest, ANulByteInARuleFileIsAnErrorAtItsLineAndColumn) {
  const LoadResult r = load_rule_text("r.yaml", "version: 1\n\0\n"s);
  EXPECT_FALSE(r.rules);
  EXPECT_EQ(only_error(r.diagnostics).location.to_string(), "r.yaml:2:1");
}

TEST(YamlTextTest, AFactsFileThatIsNotUtf8IsAnErrorAtTheMalformedByte) {
  Diagnostics d;
  (void)parse_facts("f.yaml", "facts:\n  - l(\xc3(b)\n", d);
  EXPECT_EQ(only_error(d).location.to_string(), "f.yaml:2:7");
}

}  // namespace
}  // namespace scenekb::rules
