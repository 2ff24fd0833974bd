// The command line against inputs made to break it: nesting thousands deep, a sum of
// thousands of terms, includes thousands of files deep, a derivation tens of thousands of
// steps deep, a 10 MB line, an endless device, runaway rules, and output that cannot be
// written. Every input is generated here, at test time (none is committed). Each must end in a
// located error or a bounded answer with the documented exit status: never a crash, a hang,
// or a silent success.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"

namespace scenekb::cli {
namespace {

using ::testing::HasSubstr;

struct Outcome {
  int status;
  std::string out;
  std::string err;
};

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_hostile_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& text) {
    std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  static Outcome run(const std::vector<std::string>& args) {
    std::ostringstream out;
    std::ostringstream err;
    const int status = cli::run(args, out, err);
    return {status, out.str(), err.str()};
  }

  std::filesystem::path dir_;
};

const char* const kBlocks = R"(version: 1
predicates:
  block: [symbol]
  succ: [number, number]
  seed: [number]
rules:
  start:
    when: seed(?x)
    then: reach(?x)
  next:
    when:
      - reach(?x)
      - succ(?x, ?y)
    then: reach(?y)
)";

TEST_F(Hostile, ParenthesesThousandsDeepInARuleAreALocatedError) {
  const std::string deep = std::string(5000, '(') + "?x" + std::string(5000, ')') + " > 0";
  const std::string rules =
      file("rules.yaml", std::string(kBlocks) + "  deep:\n    when:\n" +
                             "      - seed(?x)\n      - " + deep + "\n    then: deep(?x)\n");
  const Outcome r = run({"check", rules});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("rules.yaml:18:"));
  EXPECT_THAT(r.err, HasSubstr("nested too deeply"));
}

TEST_F(Hostile, ASumOfThousandsOfTermsIsALocatedError) {
  std::string sum = "?x";
  for (int i = 0; i < 5000; ++i) sum += " + 1";
  const std::string rules =
      file("rules.yaml", std::string(kBlocks) + "  wide:\n    when:\n" +
                             "      - seed(?x)\n      - " + sum + " > 0\n    then: wide(?x)\n");
  const Outcome r = run({"check", rules});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("nested too deeply"));
}

TEST_F(Hostile, DeepNestingInAFactAQueryAndAnExplainedAtomIsAnError) {
  const std::string rules = file("rules.yaml", kBlocks);
  const std::string deep = "seed(" + std::string(4000, '(') + "1" + std::string(4000, ')') + ")";
  const std::string facts = file("facts.yaml", "facts:\n  - " + deep + "\n");
  Outcome r = run({"eval", "--rules", rules, "--facts", facts});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("facts.yaml:2:"));
  EXPECT_THAT(r.err, HasSubstr("nested too deeply"));
  const std::string plain = file("plain.yaml", "facts:\n  - seed(1)\n");
  r = run({"eval", "--rules", rules, "--facts", plain, "--query", deep});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("nested too deeply"));
  r = run({"explain", "--rules", rules, "--facts", plain, deep});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("nested too deeply"));
}

TEST_F(Hostile, IncludesThousandsDeepAreALocatedError) {
  const int depth = 3000;
  for (int i = 0; i < depth; ++i) {
    file("f" + std::to_string(i) + ".yaml",
         "version: 1\ninclude: [f" + std::to_string(i + 1) + ".yaml]\n");
  }
  file("f" + std::to_string(depth) + ".yaml", "version: 1\n");
  const Outcome r = run({"check", (dir_ / "f0.yaml").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("includes nested too deeply"));
  EXPECT_LT(r.err.size(), 10'000U);
}

TEST_F(Hostile, ExplainOfADerivationTwentyThousandStepsDeepIsTruncatedAndSaysSo) {
  const std::string rules = file("rules.yaml", kBlocks);
  std::string facts = "facts:\n  - seed(0)\n";
  for (int i = 0; i < 20000; ++i) {
    facts += "  - succ(" + std::to_string(i) + ", " + std::to_string(i + 1) + ")\n";
  }
  const std::string path = file("facts.yaml", facts);
  // The depth, not the lines, bounds this one.
  const Outcome r =
      run({"explain", "--rules", rules, "--facts", path, "--lines", "1000000", "reach(20000)"});
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.out, HasSubstr("not shown here"));
  EXPECT_LT(r.out.size(), 100'000U);  // not 200 MB of indentation
  const Outcome deeper = run({"explain", "--rules", rules, "--facts", path, "--depth", "300",
                              "--lines", "1000000", "reach(20000)"});
  EXPECT_GT(deeper.out.size(), r.out.size());
}

TEST_F(Hostile, ATenMegabyteLineIsQuotedAsAWindowNotEchoed) {
  const std::string rules = file("rules.yaml", kBlocks);
  constexpr std::size_t kTenMegabytes = 10'000'000;
  std::string line = "block(a";
  line.reserve(kTenMegabytes + 500'000);
  while (line.size() < kTenMegabytes) line += ", a";
  std::string symbol;
  symbol.resize(kTenMegabytes, 'x');
  const std::string jsonl =
      file("facts.jsonl", "{\"pred\": \"block\", \"args\": [\"" + symbol + "\", 1]}\n");
  const std::string yaml = file("facts.yaml", "facts:\n  - " + line + ")\n");
  for (const std::string& facts : {yaml, jsonl}) {
    const Outcome r = run({"eval", "--rules", rules, "--facts", facts});
    EXPECT_EQ(r.status, 1) << facts;
    EXPECT_LT(r.err.size(), 2'000U) << facts;
  }
}

TEST_F(Hostile, AnEndlessDeviceAsFactsEndsAtTheInputLimit) {
  const std::string rules = file("rules.yaml", kBlocks);
  const Outcome r =
      run({"eval", "--rules", rules, "--facts", "/dev/zero", "--max-input-bytes", "1000000"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("more than the limit of 1000000 bytes"));
}

TEST_F(Hostile, ARunawayClosureEndsAtMaxFactsNamingTheRule) {
  const std::string rules = file("rules.yaml", R"(version: 1
predicates:
  edge: [number, number]
rules:
  path_base:
    when: edge(?a, ?b)
    then: path(?a, ?b)
  path_step:
    when:
      - path(?a, ?b)
      - edge(?b, ?c)
    then: path(?a, ?c)
)");
  std::string facts = "facts:\n";
  for (int i = 0; i < 2000; ++i) {
    facts += "  - edge(" + std::to_string(i) + ", " + std::to_string(i + 1) + ")\n";
  }
  const Outcome r =
      run({"eval", "--rules", rules, "--facts", file("facts.yaml", facts), "--max-facts", "50000"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("rules.yaml:8:3: error:"));
  EXPECT_THAT(r.err, HasSubstr("max_facts = 50000"));
  EXPECT_THAT(r.err, HasSubstr("'path_step'"));
  EXPECT_THAT(r.err, HasSubstr("--max-facts"));
}

TEST_F(Hostile, ATwelveWayCrossProductEndsAtMaxJustifications) {
  std::string rules = "version: 1\npredicates:\n  v: [number]\nrules:\n  cross:\n    when:\n";
  std::string head = "c(";
  for (int i = 0; i < 12; ++i) {
    rules += "      - v(?x" + std::to_string(i) + ")\n";
    head += std::string(i ? ", " : "") + "?x" + std::to_string(i);
  }
  rules += "    then: " + head + ")\n";
  const std::string facts = "facts:\n  - v(1)\n  - v(2)\n  - v(3)\n  - v(4)\n";
  const Outcome r = run({"eval", "--rules", file("rules.yaml", rules), "--facts",
                         file("facts.yaml", facts), "--max-justifications", "100000"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("max_justifications = 100000"));
  EXPECT_THAT(r.err, HasSubstr("'cross'"));
}

TEST_F(Hostile, TenThousandChainedRulesCheckAndEvaluate) {
  std::string rules = "version: 1\npredicates:\n  p0: [symbol]\nrules:\n";
  for (int i = 0; i < 10000; ++i) {
    rules += "  r" + std::to_string(i) + ":\n    when:\n      - p" + std::to_string(i) + "(?x)\n";
    if (i % 100 == 0 && i >= 100) rules += "      - not p" + std::to_string(i - 50) + "(never)\n";
    rules += "    then: p" + std::to_string(i + 1) + "(?x)\n";
  }
  const std::string path = file("rules.yaml", rules);
  Outcome r = run({"check", path});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("10000 rules"));
  r = run({"eval", "--rules", path, "--facts", file("facts.yaml", "facts:\n  - p0(a)\n"), "--query",
           "p10000(?x)"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "p10000(a)\n");
}

// Through the real executable: a full disk and a closed stdout are errors, not exit 0.
int shell(const std::string& command) {
  // The commands are this file's own, redirections included: a shell is what they need.
  const int status = std::system(command.c_str());  // NOLINT(bugprone-command-processor)
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(Hostile, OutputThatCannotBeWrittenIsAnErrorWithTheSystemsReason) {
  const std::string rules = file("rules.yaml", kBlocks);
  const std::string facts = file("facts.yaml", "facts:\n  - seed(1)\n");
  const std::string err = (dir_ / "err.txt").string();
  const std::string command =
      std::string(SCENEKB_BINARY) + " eval --rules " + rules + " --facts " + facts + " 2>" + err;
  EXPECT_EQ(shell(command + " >/dev/full"), 1);
  std::ifstream in(err);
  const std::string full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(full, HasSubstr("No space left on device"));
  EXPECT_EQ(shell(command + " >&-"), 1);
  EXPECT_EQ(shell(command + " >/dev/null"), 0);
}

}  // namespace
}  // namespace scenekb::cli
