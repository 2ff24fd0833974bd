#include "pcl_cloud.h"

namespace scenekb::perception::detail {

Cloud::Ptr to_pcl(const RgbdFrame& frame) {
  auto cloud = std::make_shared<Cloud>();
  cloud->width = static_cast<std::uint32_t>(frame.width);
  cloud->height = static_cast<std::uint32_t>(frame.height);
  cloud->is_dense = false;
  cloud->points.resize(frame.points.size());
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    Point& p = cloud->points[i];
    p.getVector3fMap() = frame.points[i];
    const Rgb c = i < frame.colors.size() ? frame.colors[i] : Rgb{0, 0, 0};
    p.r = c[0];
    p.g = c[1];
    p.b = c[2];
    p.a = 255;
  }
  return cloud;
}

}  // namespace scenekb::perception::detail
