// The command knows the tabletop domain's functions: check accepts them, eval computes them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.h"

namespace scenekb::cli {
namespace {

class DomainBuiltins : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_domain_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    write("rules.yaml", R"(version: 1
predicates:
  box: [symbol, number, number, number, number, number, number, number, number, number, number]
params:
  tolerance: 0.01
rules:
  on:
    when:
      - box(?a, ?xa, ?ya, ?za, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza)
      - box(?b, ?xb, ?yb, ?zb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb)
      - ?a != ?b
      - footprint_overlap(?xa, ?ya, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza, ?xb, ?yb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb) > 0.2
      - abs(box_bottom(?za, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza) - box_top(?zb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb)) < $tolerance
    then: on(?a, ?b)
)");
    write("facts.yaml", R"(facts:
  - box(b1, 0.0, 0.0, 0.025, 1, 0, 0, 0, 0.05, 0.05, 0.05)
  - box(b2, 0.01, 0.0, 0.075, 1, 0, 0, 0, 0.05, 0.05, 0.05)
)");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  int run_command(std::vector<std::string> args, std::string& out_text, std::string& err_text) {
    for (std::string& a : args) {
      if (a.ends_with(".yaml")) a = (dir_ / a).string();
    }
    std::ostringstream out;
    std::ostringstream err;
    const int status = run(args, out, err);
    out_text = out.str();
    err_text = err.str();
    return status;
  }

  std::filesystem::path dir_;
};

TEST_F(DomainBuiltins, CheckKnowsTheGeometryFunctions) {
  std::string out;
  std::string err;
  EXPECT_EQ(run_command({"check", "rules.yaml"}, out, err), 0) << err;
  EXPECT_THAT(out, ::testing::HasSubstr("ok, 1 rule"));
}

TEST_F(DomainBuiltins, EvalDerivesOnFromTheBoxes) {
  std::string out;
  std::string err;
  EXPECT_EQ(run_command(
                {"eval", "--rules", "rules.yaml", "--facts", "facts.yaml", "--query", "on(?a, ?b)"},
                out, err),
            0)
      << err;
  EXPECT_EQ(out, "on(b2, b1)\n");
}

TEST_F(DomainBuiltins, AGeometryFunctionWithTheWrongArityIsAnError) {
  write("bad.yaml", R"(version: 1
predicates:
  z: [symbol, number]
rules:
  low:
    when:
      - z(?a, ?z)
      - box_bottom(?z) < 0.1
    then: low(?a)
)");
  std::string out;
  std::string err;
  EXPECT_EQ(run_command({"check", "bad.yaml"}, out, err), 1);
  EXPECT_THAT(err, ::testing::HasSubstr("'box_bottom' takes 8 or 10 arguments, not 1"));
}

}  // namespace
}  // namespace scenekb::cli
