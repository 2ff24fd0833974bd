// The command knows the tabletop domain's functions: check accepts them, eval computes them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.h"

namespace scenekb::cli {
namespace {

// The numbers of an atom's text, in order: `seen(a, 0.5, -1)` gives 0.5, -1.
std::vector<double> numbers_of(const std::string& atom) {
  std::vector<double> out;
  std::stringstream in(atom.substr(atom.find('(') + 1));
  std::string field;
  while (std::getline(in, field, ',')) {
    // A symbol is no number: skipped.
    const std::size_t start = field.find_first_not_of(' ');
    if (start == std::string::npos) continue;
    const char c = field[start];
    if ((c >= '0' && c <= '9') || c == '-' || c == '.') out.push_back(std::stod(field));
  }
  return out;
}

class DomainBuiltins : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_domain_" + std::to_string(::getpid()) + "_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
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

TEST_F(DomainBuiltins, DocsBuiltinsIsWhatTheBuiltinsCommandPrints) {
  std::string out;
  std::string err;
  ASSERT_EQ(run_command({"builtins", "--markdown"}, out, err), 0) << err;
  std::ifstream doc(std::string(SCENEKB_SOURCE_DIR) + "/docs/builtins.md");
  ASSERT_TRUE(doc) << "docs/builtins.md is missing: scenekb builtins --markdown > docs/builtins.md";
  std::stringstream text;
  text << doc.rdbuf();
  EXPECT_EQ(text.str(), out) << "regenerate it: scenekb builtins --markdown > docs/builtins.md";
}

TEST_F(DomainBuiltins, ABoxPassedAsOneValueGivesWhatItsNumbersGive) {
  write("records.yaml", R"(version: 1
types:
  point: [x: number, y: number, z: number]
  quaternion: [w: number, x: number, y: number, z: number]
  dimensions: [x: number, y: number, z: number]
  box: {of: [pose, extents]}
predicates:
  pose: {args: [id: symbol, at: point, rotation: quaternion], key: 1}
  extents: {args: [id: symbol, size: dimensions], key: 1}
rules:
  flat:
    when:
      - pose(?a, ?xa, ?ya, ?za, ?qwa, ?qxa, ?qya, ?qza)
      - pose(?b, ?xb, ?yb, ?zb, ?qwb, ?qxb, ?qyb, ?qzb)
      - extents(?a, ?exa, ?eya, ?eza)
      - extents(?b, ?exb, ?eyb, ?ezb)
      - ?a < ?b
      - let ?g = footprint_gap(?xa, ?ya, ?qwa, ?qxa, ?qya, ?qza, ?exa, ?eya, ?eza, ?xb, ?yb, ?qwb, ?qxb, ?qyb, ?qzb, ?exb, ?eyb, ?ezb)
    then: flat(?a, ?b, ?g)
  boxed:
    when:
      - pose(?a, _, _)
      - pose(?b, _, _)
      - ?a < ?b
      - let ?g = footprint_gap(box(?a), box(?b))
    then: boxed(?a, ?b, ?g)
  bottom:
    when: let ?z = box_bottom(box(?a))
    then: bottom(?a, ?z)
)");
  write("boxes.yaml", R"(facts:
  - pose(b1, 0.0, 0.0, 0.025, 0.9238795, 0, 0, 0.3826834)
  - pose(b2, 0.12, 0.03, 0.075, 1, 0, 0, 0)
  - extents(b1, 0.05, 0.05, 0.05)
  - extents(b2, 0.08, 0.04, 0.05)
)");
  std::string out;
  std::string err;
  ASSERT_EQ(run_command({"eval", "--rules", "records.yaml", "--facts", "boxes.yaml", "--query",
                         "flat(b1, b2, ?g)"},
                        out, err),
            0)
      << err;
  const std::string flat = out.substr(out.find(", b2, "));
  ASSERT_EQ(run_command({"eval", "--rules", "records.yaml", "--facts", "boxes.yaml", "--query",
                         "boxed(b1, b2, ?g)"},
                        out, err),
            0)
      << err;
  EXPECT_EQ(out.substr(out.find(", b2, ")), flat);
  EXPECT_NE(flat, ", b2, 0.0)\n");  // apart: a gap that is not 0
  ASSERT_EQ(run_command({"eval", "--rules", "records.yaml", "--facts", "boxes.yaml", "--query",
                         "bottom(b2, ?z)"},
                        out, err),
            0)
      << err;
  EXPECT_NEAR(numbers_of(out).at(0), 0.05, 1e-12);
}

TEST_F(DomainBuiltins, CameraFrameFunctionsSeeAPointToTheRightAsPositive) {
  // A camera at 1 m above the table looking straight down (its +z is the table's -z): with
  // the rotation of pi about x, its x is the table's x and its y the table's -y.
  write("camera.yaml", R"(version: 1
types:
  point: [x: number, y: number, z: number]
  quaternion: [w: number, x: number, y: number, z: number]
predicates:
  at: {args: [id: symbol, p: point], key: 1}
  camera: {args: [at: point, rotation: quaternion, hfov: number, vfov: number], key: 0}
rules:
  seen:
    when:
      - at(?o, ?p)
      - let ?x = camera_x(?p, camera())
      - let ?z = camera_z(?p, camera())
      - let ?u = image_x(?p, camera())
      - let ?b = bearing(?p, camera())
    then: seen(?o, ?x, ?z, ?u, ?b)
)");
  write("scene.yaml", R"(facts:
  - camera(0, 0, 1, 0, 1, 0, 0, 90, 60)
  - at(right, 0.5, 0, 0)
  - at(left, -0.5, 0, 0)
)");
  std::string out;
  std::string err;
  ASSERT_EQ(run_command({"eval", "--rules", "camera.yaml", "--facts", "scene.yaml", "--query",
                         "seen(?o, ?x, ?z, ?u, ?b)"},
                        out, err),
            0)
      << err;
  // 0.5 m right at 1 m depth: image_x is tan(26.57 deg) / tan(45 deg) = 0.5, bearing 26.57.
  const std::size_t right = out.find("seen(right");
  ASSERT_NE(right, std::string::npos) << out;
  const std::vector<double> r = numbers_of(out.substr(right, out.find('\n', right) - right));
  const std::size_t left = out.find("seen(left");
  ASSERT_NE(left, std::string::npos) << out;
  const std::vector<double> l = numbers_of(out.substr(left, out.find('\n', left) - left));
  const double bearing = std::atan2(0.5, 1.0) * 180 / M_PI;
  const std::vector<double> expected_right = {0.5, 1.0, 0.5, bearing};
  const std::vector<double> expected_left = {-0.5, 1.0, -0.5, -bearing};
  ASSERT_EQ(r.size(), 4U);
  ASSERT_EQ(l.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r[i], expected_right[i], 1e-12) << i;
    EXPECT_NEAR(l[i], expected_left[i], 1e-12) << i;
  }
}

}  // namespace
}  // namespace scenekb::cli
