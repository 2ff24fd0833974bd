// Meshes: made boxes and cylinders face outwards; PLY files are read through PCL, bad ones
// refused with their path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>

#include "mosd_test_support.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/mesh.h"

namespace scenekb::perception {
namespace {

// Every triangle's normal (by its winding) points away from the centre.
void expect_outward(const TriangleMesh& m) {
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3f a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    EXPECT_GT(n.dot((a + b + c) / 3), 0) << t.transpose();
  }
}

TEST(Mesh, ABoxHasTwelveTrianglesFacingOutwards) {
  const TriangleMesh box = make_box({0.1, 0.2, 0.3});
  EXPECT_EQ(box.vertices.size(), 8U);
  EXPECT_EQ(box.triangles.size(), 12U);
  EXPECT_FLOAT_EQ(box.vertices[7].z(), 0.15F);
  expect_outward(box);
}

TEST(Mesh, ACylinderHasFourTrianglesPerSideFacingOutwards) {
  const TriangleMesh c = make_cylinder(0.03, 0.1, 16);
  EXPECT_EQ(c.triangles.size(), 64U);
  expect_outward(c);
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

TEST(Ply, AQuadFaceBecomesTwoTrianglesAndVertexColorsAreKept) {
  const auto path = write("scenekb_quad.ply",
                          "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                          "property float y\nproperty float z\nproperty uchar red\n"
                          "property uchar green\nproperty uchar blue\nelement face 1\n"
                          "property list uchar int vertex_indices\nend_header\n"
                          "0 0 0 255 0 0\n1000 0 0 255 0 0\n1000 1000 0 0 255 0\n"
                          "0 1000 0 0 255 0\n4 0 1 2 3\n");
  const TriangleMesh m = load_ply(path.string(), 0.001);
  std::filesystem::remove(path);
  ASSERT_EQ(m.triangles.size(), 2U);
  EXPECT_FLOAT_EQ(m.vertices[2].x(), 1.0F);  // millimetres scaled to metres
  ASSERT_EQ(m.vertex_colors.size(), 4U);
  EXPECT_EQ(m.vertex_colors[0], (Rgb{255, 0, 0}));
  EXPECT_EQ(m.vertex_colors[3], (Rgb{0, 255, 0}));
}

TEST(Ply, AFaceNamingAMissingVertexIsAnErrorNamingTheFile) {
  const auto path = write("scenekb_bad_face.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 1\n"
                          "property list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n1 1 0\n3 0 1 7\n");
  EXPECT_THAT([&] { (void)load_ply(path.string()); },
              ::testing::ThrowsMessage<PerceptionError>(::testing::AllOf(
                  ::testing::HasSubstr(path.string()), ::testing::HasSubstr("vertex 7"))));
  std::filesystem::remove(path);
  EXPECT_THAT([] { (void)load_ply("/nonexistent/model.ply"); },
              ::testing::ThrowsMessage<PerceptionError>(
                  ::testing::HasSubstr("/nonexistent/model.ply: error: no such file")));
  EXPECT_THAT([] { (void)load_ply("/dev/zero"); },
              ::testing::ThrowsMessage<PerceptionError>(
                  ::testing::HasSubstr("/dev/zero: error: is not a regular file")));
}

TEST(Ply, ANonFiniteVertexOrNonFloatCoordinatesAreRefused) {
  // A NaN vertex made every extent and template of the model NaN.
  const auto nan_path = write("scenekb_nan_vertex.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 1\n"
                              "property list uchar int vertex_indices\nend_header\n"
                              "nan 0 0\n1 0 0\n1 1 0\n3 0 1 2\n");
  EXPECT_THAT(
      [&] { (void)load_ply(nan_path.string()); },
      ::testing::ThrowsMessage<PerceptionError>(::testing::HasSubstr("vertex 0 is not finite")));
  std::filesystem::remove(nan_path);
  // Double coordinates: PCL's conversion would leave them all zero.
  const auto double_path = write("scenekb_double_vertex.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\n"
                                 "property double y\nproperty double z\nelement face 1\n"
                                 "property list uchar int vertex_indices\nend_header\n"
                                 "0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n");
  EXPECT_THAT([&] { (void)load_ply(double_path.string()); },
              ::testing::ThrowsMessage<PerceptionError>(::testing::HasSubstr("must be a float")));
  std::filesystem::remove(double_path);
}

TEST(Mesh, ExtentsCountOnlyTheVerticesFacesUse) {
  TriangleMesh m = make_box({0.1, 0.2, 0.3});
  m.vertices.emplace_back(1e30F, 1e30F, 1e30F);  // no face names it
  EXPECT_TRUE(extents_of(m).isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-6));
}

TEST(Ply, TheLinemodOccludedModelsLoadInMetresWithTheirColors) {
  const auto data = testing::shared_data();
  if (!data) GTEST_SKIP() << testing::kNoDataMessage;
  const auto path = *data / "bop_lmo" / "models" / "obj_000001.ply";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const TriangleMesh ape = load_ply(path.string(), 0.001);
  EXPECT_EQ(ape.vertices.size(), 5841U);
  EXPECT_EQ(ape.triangles.size(), 11678U);
  EXPECT_EQ(ape.vertex_colors.size(), ape.vertices.size());
  Eigen::AlignedBox3f bounds;
  for (const auto& v : ape.vertices) bounds.extend(v);
  // models_info.json: the ape's box is 75.87 x 77.60 x 91.77 mm.
  EXPECT_NEAR(bounds.sizes().x(), 0.07587, 1e-4);
  EXPECT_NEAR(bounds.sizes().y(), 0.07760, 1e-4);
  EXPECT_NEAR(bounds.sizes().z(), 0.09177, 1e-4);
}

}  // namespace
}  // namespace scenekb::perception
