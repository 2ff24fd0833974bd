// Between RgbdFrame (plain data) and PCL's clouds. Internal to perception/.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception::detail {

using Point = pcl::PointXYZRGBA;
using Cloud = pcl::PointCloud<Point>;

/// The frame as a PCL cloud of the same size and organization (NaN points stay NaN).
Cloud::Ptr to_pcl(const RgbdFrame& frame);

}  // namespace scenekb::perception::detail
