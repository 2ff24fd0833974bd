// The model file: boxes, cylinders and PLY meshes become models with their attributes and
// extents, the views are read, and every mistake is reported at its file, line and column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scenekb/perception/errors.h"
#include "scenekb/perception/model_file.h"

namespace scenekb::perception {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ModelFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("scenekb_models_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text, const std::string& name = "models.yaml") {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string error(const std::string& text) {
    const std::string path = write(text);
    try {
      (void)read_model_file(path);
    } catch (const PerceptionError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

// A 2 x 4 x 6 mm (in the file's units) triangle fan: enough for extents.
constexpr const char* kPly = R"(ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 2
property list uchar int vertex_indices
end_header
-1 -2 -3
1 -2 -3
1 2 3
-1 2 3
3 0 1 2
3 0 2 3
)";

TEST_F(ModelFiles, BoxesCylindersAndMeshesBecomeModels) {
  write(kPly, "part.ply");
  const ModelFile f = read_model_file(write(R"(version: 1
models:
  - {name: cube_red, type: cube, color: red, size: small, box: [0.05, 0.05, 0.05], rgb: [200, 30, 30]}
  - {name: can, type: can, color: blue, size: large, cylinder: {radius: 0.03, height: 0.1}}
  - {name: part, type: part, color: grey, size: small, mesh: part.ply, scale: 0.001}
views: {azimuths: 6, elevations_deg: [40], distances_m: [0.9]}
)"));
  ASSERT_EQ(f.models.size(), 3U);
  EXPECT_EQ(f.models[0].name, "cube_red");
  EXPECT_EQ(f.models[0].shape, "box");
  EXPECT_EQ(f.models[0].rgb, (Rgb{200, 30, 30}));
  EXPECT_TRUE(f.models[1].extents.isApprox(Eigen::Vector3d(0.06, 0.06, 0.1)));
  EXPECT_EQ(f.models[1].shape, "cylinder");
  EXPECT_TRUE(f.models[2].extents.isApprox(Eigen::Vector3d(0.002, 0.004, 0.006), 1e-5));
  ASSERT_TRUE(f.models[2].mesh);
  EXPECT_EQ(f.models[2].mesh->triangles.size(), 2U);
  EXPECT_EQ(f.views.azimuths, 6);
  EXPECT_THAT(f.views.elevations_deg, ::testing::ElementsAre(40.0));
}

TEST_F(ModelFiles, AnUnknownKeyIsReportedAtItsLineAndColumn) {
  EXPECT_THAT(error("version: 1\nmodels:\n  - name: a\n    colour: red\n"),
              HasSubstr("models.yaml:4:5: error: unknown key 'colour' in a model"));
}

TEST_F(ModelFiles, AModelNeedsExactlyOneShape) {
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s}\n"),
              HasSubstr("3:5: error: model 'a' needs exactly one of box, cylinder, mesh"));
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, 1, "
                    "1], cylinder: {radius: 1, height: 1}}\n"),
              HasSubstr("needs exactly one of"));
}

TEST_F(ModelFiles, TwoModelsOfOneNameAreRefused) {
  EXPECT_THAT(error("version: 1\nmodels:\n"
                    "  - {name: a, type: t, color: c, size: s, box: [1, 1, 1]}\n"
                    "  - {name: a, type: t, color: c, size: s, box: [1, 1, 1]}\n"),
              HasSubstr("4:5: error: a second model named 'a'"));
}

TEST_F(ModelFiles, BadNumbersAreRefused) {
  EXPECT_THAT(
      error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, -1, 1]}\n"),
      HasSubstr("box must be positive"));
  EXPECT_THAT(
      error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, 1]}\n"),
      HasSubstr("box must be a list of 3 numbers"));
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, 1, "
                    "1], rgb: [300, 0, 0]}\n"),
              HasSubstr("rgb values must be whole, 0..255"));
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, 1, "
                    "1]}\nviews: {distances_m: [.nan]}\n"),
              HasSubstr("distances_m must be a number"));
}

TEST_F(ModelFiles, ASecondKeyOfOneNameIsRefusedNotIgnored) {
  // yaml-cpp keeps the first and drops the second without a word.
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [0.05, "
                    "0.05, 0.05], box: [1, 1, 1]}\n"),
              HasSubstr("3:68: error: a second 'box' in a model"));
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, 1, "
                    "1]}\nviews: {azimuths: 4}\nviews: {azimuths: 8}\n"),
              HasSubstr("5:1: error: a second 'views' in the model file"));
}

TEST_F(ModelFiles, SizesOutsideATabletopAndTooManyViewsAreRefused) {
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1e308, "
                    "1, 1]}\n"),
              HasSubstr("box must be between 1 mm and 10 m"));
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, 1, "
                    "1]}\nviews: {distances_m: [0.01]}\n"),
              HasSubstr("distances_m must be within 0.1..10 m"));
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, box: [1, 1, "
                    "1]}\nviews: {azimuths: 360, elevations_deg: [10, 20, 30, 40, 50, 60], "
                    "distances_m: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4]}\n"),
              HasSubstr("21600 training views"));
}

TEST_F(ModelFiles, BrokenYamlIsReportedAtItsLineAndColumn) {
  EXPECT_THAT(error("version: 1\nmodels: [\n  {name: a\n"), HasSubstr("models.yaml:4:1: error: "));
}

TEST_F(ModelFiles, AControlCharacterOrABadByteIsReportedAtItsLineAndColumn) {
  using namespace std::string_literals;
  // A model's name becomes a fact's symbol: yaml-cpp would misread the NUL inside quotes.
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: 'a\0b', type: t, color: c, size: s, "
                    "box: [0.05, 0.05, 0.05]}\n"s),
              HasSubstr("models.yaml:3:14: error: a control character (0x00)"));
  EXPECT_THAT(error("version: 1\nmodels:\n  - {name: caf\xe9, type: t}\n"),
              HasSubstr("models.yaml:3:15: error: the file is not UTF-8"));
}

// Each model is read whole or left at its first mistake, and every model's mistake is
// reported at once, with its line quoted.
TEST_F(ModelFiles, EveryMistakeOfEveryModelIsReportedAtOnce) {
  const std::string message = error(
      "version: 1\nmodels:\n"
      "  - {name: a, type: t, color: c, size: s, box: [1, -1, 1]}\n"
      "  - {name: b, type: t, color: c, size: s, box: [1, 1, 1]}\n"
      "  - {name: c, type: t, colour: c, size: s, box: [1, 1, 1]}\n"
      "views: {distances_m: [0.01]}\n");
  EXPECT_THAT(message, HasSubstr("models.yaml:3:52: error: box must be positive"));
  EXPECT_THAT(message, HasSubstr("models.yaml:5:24: error: unknown key 'colour' in a model"));
  EXPECT_THAT(message, HasSubstr("models.yaml:6:22: error: distances_m must be within"));
  EXPECT_THAT(message, HasSubstr(" 5 |   - {name: c, type: t, colour: c"));
}

TEST_F(ModelFiles, AMissingMeshOrFileIsNamed) {
  EXPECT_THAT(
      error("version: 1\nmodels:\n  - {name: a, type: t, color: c, size: s, mesh: none.ply}\n"),
      HasSubstr("none.ply"));
  EXPECT_THROW((void)read_model_file((dir_ / "absent.yaml").string()), PerceptionError);
  EXPECT_THAT(error("models: []\n"), HasSubstr("version: 1"));
}

}  // namespace
}  // namespace scenekb::perception
