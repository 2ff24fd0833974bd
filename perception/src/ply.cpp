// PLY meshes through PCL's reader (pcl/io/ply_io.h, no VTK).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "ply_header.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/mesh.h"

namespace scenekb::perception {

TriangleMesh load_ply(const std::string& path, double scale) {
  if (!std::filesystem::is_regular_file(path))
    throw PerceptionError(path,
                          std::filesystem::exists(path) ? "is not a regular file" : "no such file");
  {
    std::ifstream in(path, std::ios::binary);
    std::string head(std::size_t{64} << 10, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) throw PerceptionError(path, "cannot read it: " + ec.message());
    (void)detail::check_ply_header(path, head, size);
  }
  pcl::PolygonMesh polygons;
  pcl::PLYReader reader;
  if (reader.read(path, polygons) < 0) throw PerceptionError(path, "cannot read it as a PLY mesh");
  if (polygons.polygons.empty()) throw PerceptionError(path, "the mesh has no faces");

  // PCL converts only float coordinates; others would be read as zeros.
  for (const char* axis : {"x", "y", "z"}) {
    const int f = pcl::getFieldIndex(polygons.cloud, axis);
    if (f < 0) throw PerceptionError(path, std::string("the vertices have no '") + axis + "'");
    if (polygons.cloud.fields[static_cast<std::size_t>(f)].datatype != pcl::PCLPointField::FLOAT32)
      throw PerceptionError(path,
                            std::string("vertex property '") + axis + "' must be a float (32-bit)");
  }
  if (!(std::isfinite(scale) && scale > 0))
    throw PerceptionError(path, "the scale must be positive");

  TriangleMesh mesh;
  const bool colored = pcl::getFieldIndex(polygons.cloud, "rgb") >= 0 ||
                       pcl::getFieldIndex(polygons.cloud, "rgba") >= 0;
  if (colored) {
    pcl::PointCloud<pcl::PointXYZRGB> cloud;
    pcl::fromPCLPointCloud2(polygons.cloud, cloud);
    for (const auto& p : cloud.points) {
      mesh.vertices.push_back(p.getVector3fMap() * static_cast<float>(scale));
      mesh.vertex_colors.push_back(Rgb{p.r, p.g, p.b});
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(polygons.cloud, cloud);
    for (const auto& p : cloud.points)
      mesh.vertices.push_back(p.getVector3fMap() * static_cast<float>(scale));
  }
  const auto n = static_cast<long>(mesh.vertices.size());
  auto vertex = [&](long i) {
    if (i < 0 || i >= n)
      throw PerceptionError(
          path, "a face names vertex " + std::to_string(i) + " of " + std::to_string(n));
    return static_cast<int>(i);
  };
  for (const pcl::Vertices& face : polygons.polygons) {
    const auto& v = face.vertices;
    for (std::size_t k = 2; k < v.size(); ++k)  // a fan: faces are convex in PLY files
      mesh.triangles.emplace_back(vertex(v[0]), vertex(v[k - 1]), vertex(v[k]));
  }
  if (mesh.triangles.empty()) throw PerceptionError(path, "the mesh has no triangles");
  // A NaN or infinite vertex would make every box, extent and template built from the mesh
  // meaningless (a NaN is also skipped by min/max, so the result would depend on order).
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw PerceptionError(path, "vertex " + std::to_string(i) + " is not finite" +
                                      " (after scaling by " + std::to_string(scale) + ")");
  return mesh;
}

}  // namespace scenekb::perception
