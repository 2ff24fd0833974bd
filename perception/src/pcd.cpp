#include "scenekb/perception/pcd.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "pcd_header.h"
#include "scenekb/perception/errors.h"

namespace scenekb::perception {

namespace {

bool has_field(const pcl::PCLPointCloud2& blob, const char* name) {
  return pcl::getFieldIndex(blob, name) >= 0;
}

// The Kinect's intrinsics at 640x480, scaled to the cloud's size when it is a simple
// fraction of it; other sizes have no known camera.
std::optional<Intrinsics> kinect_intrinsics_for(int width, int height) {
  for (int scale : {1, 2, 4}) {
    if (width * scale == 640 && height * scale == 480) {
      Intrinsics k;
      k.fx = k.fy = 525.0 / scale;
      k.cx = (640.0 / scale - 1) / 2;
      k.cy = (480.0 / scale - 1) / 2;
      k.width = width;
      k.height = height;
      return k;
    }
  }
  return std::nullopt;
}

}  // namespace

LabelledFrame read_pcd(const std::string& path) {
  // PCL's reader loops forever on a directory, and would read /dev/zero until memory ends.
  if (!std::filesystem::is_regular_file(path)) throw PerceptionError(path, "is not a regular file");
  // PCL's reader goes on after much that it cannot parse, and crashes or returns garbage on
  // some of it: the file is checked first (pcd_header.h).
  const detail::PcdLayout layout = detail::check_pcd_file(path);
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int version = 0;
  if (reader.read(path, blob, origin, orientation, version) < 0)
    throw PerceptionError(path, "cannot read it as a PCD file");
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (n != static_cast<std::size_t>(layout.points) || blob.data.size() != n * blob.point_step)
    throw PerceptionError(path, "PCL read another cloud than the header describes");

  LabelledFrame out;
  RgbdFrame& frame = out.frame;
  frame.width = static_cast<int>(blob.width);
  frame.height = static_cast<int>(blob.height);
  if (frame.organized()) frame.intrinsics = kinect_intrinsics_for(frame.width, frame.height);
  frame.points.resize(n);
  frame.colors.assign(n, Rgb{0, 0, 0});

  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (has_field(blob, "rgb") || has_field(blob, "rgba")) {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = cloud.points[i];
      frame.points[i] = p.getVector3fMap();
      frame.colors[i] = Rgb{p.r, p.g, p.b};
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    for (std::size_t i = 0; i < n; ++i) frame.points[i] = cloud.points[i].getVector3fMap();
  }
  // VIEWPOINT is the sensor's pose in the points' frame: the points are brought into the
  // sensor's own frame, the camera frame the segmenter works in (z along the view).
  const Eigen::Vector3f sensor_origin = origin.head<3>();
  const Eigen::Quaternionf sensor_orientation = orientation.normalized();
  const bool moved =
      !sensor_origin.isZero() || !sensor_orientation.isApprox(Eigen::Quaternionf::Identity());
  for (Eigen::Vector3f& p : frame.points) {
    if (moved) p = sensor_orientation.conjugate() * (p - sensor_origin);
    if (!(p.z() > 0) || !p.allFinite()) p = Eigen::Vector3f(nan, nan, nan);
  }
  if (has_field(blob, "label")) {
    pcl::PointCloud<pcl::Label> labels;
    pcl::fromPCLPointCloud2(blob, labels);
    out.labels.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.labels[i] = labels.points[i].label;
  }
  return out;
}

}  // namespace scenekb::perception
