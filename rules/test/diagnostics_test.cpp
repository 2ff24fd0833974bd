// Formatting diagnostics and suggesting names.
#include "scenekb/rules/diagnostics.h"

#include <gtest/gtest.h>

namespace scenekb::rules {
namespace {

TEST(DiagnosticsTest, AnErrorQuotesItsLineWithACaretUnderTheColumn) {
  SourceTexts sources;
  sources.add("r.yaml", "version: 1\nrules:\n  a:\n    when: pos(?b)\n");
  Diagnostics ds;
  ds.error({"r.yaml", 4, 11}, "unknown predicate 'pos'", 3);
  EXPECT_EQ(format(ds.all()[0], sources),
            "r.yaml:4:11: error: unknown predicate 'pos'\n"
            " 4 |     when: pos(?b)\n"
            "   |           ^~~\n");
}

// Found by the loader fuzzer: yaml-cpp may place an error past the end of a long line.
TEST(DiagnosticsTest, AColumnPastTheEndOfALongLineStillQuotesTheLine) {
  SourceTexts sources;
  sources.add("r.yaml", std::string(135, 'b') + "\n");
  Diagnostic d;
  d.severity = Severity::kError;
  d.location = {"r.yaml", 1, 285};
  d.message = "YAML syntax: unknown escape character";
  std::string text;
  ASSERT_NO_THROW(text = format(d, sources));
  EXPECT_NE(text.find("r.yaml:1:285: error: YAML syntax"), std::string::npos);
  EXPECT_NE(text.find(" 1 | ..." + std::string(60, 'b')), std::string::npos) << text;
  EXPECT_NE(text.find('^'), std::string::npos);
}

TEST(DiagnosticsTest, TheSummaryCountsErrorsAndWarnings) {
  Diagnostics ds;
  ds.error({"a.yaml", 1, 1}, "bad");
  ds.warning({"a.yaml", 2, 1}, "odd");
  ds.error({"a.yaml", 3, 1}, "worse");
  const std::string text = format(ds, SourceTexts{});
  EXPECT_NE(text.find("2 errors, 1 warning\n"), std::string::npos);
  EXPECT_EQ(ds.error_count(), 2U);
}

TEST(DiagnosticsTest, SortingOrdersByFileLineAndColumn) {
  Diagnostics ds;
  ds.error({"b.yaml", 1, 1}, "3");
  ds.error({"a.yaml", 5, 2}, "2");
  ds.error({"a.yaml", 5, 1}, "1");
  ds.sort();
  EXPECT_EQ(ds.all()[0].message, "1");
  EXPECT_EQ(ds.all()[2].message, "3");
}

TEST(DiagnosticsTest, DidYouMeanSuggestsOnlyCloseNames) {
  EXPECT_EQ(did_you_mean("pos", {"pose", "block", "on"}), "pose");
  EXPECT_EQ(did_you_mean("confidnce", {"confidence", "config"}), "confidence");
  EXPECT_EQ(did_you_mean("xyz", {"pose", "block"}), "");
  EXPECT_EQ(suggestion("blok", {"block"}), " (did you mean 'block'?)");
}

}  // namespace
}  // namespace scenekb::rules
