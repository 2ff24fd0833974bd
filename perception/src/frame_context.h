// What a FrameContext keeps for perception's own sources beyond its public face: the frame
// as PCL's cloud (made once, for the table and every segmentation of the frame), and the
// LINE-MOD matches of the frame, which two LINE-MOD sources of one recognizer and the same
// options share (LINE-MOD&HS filters what plain LINE-MOD matched). Internal to perception/.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pcl_cloud.h"
#include "scenekb/perception/linemod_source.h"
#include "scenekb/perception/source.h"

namespace scenekb::perception {

namespace detail {
/// A LINE-MOD source's matches on this frame: what a later source of the same recognizer and
/// options (but for the HS test) takes instead of matching again.
struct LinemodMatches {
  const LinemodRecognizer* recognizer = nullptr;
  LinemodSourceOptions options;
  std::vector<Detection> detections;  // refined, when options.refine_poses
};
}  // namespace detail

struct FrameContext::Impl {
  const RgbdFrame* frame = nullptr;
  double t = 0;
  SegmenterOptions table_options;
  kb::CameraPose camera;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  detail::Cloud::Ptr cloud;
  std::optional<std::optional<Table>> table;  // outer: fitted yet
  std::optional<std::vector<FoundSegment>> segments;
  std::map<std::string, std::vector<Detection>, std::less<>> detections;
  std::vector<detail::LinemodMatches> linemod_matches;
};

namespace detail {

struct FrameContextAccess {
  /// The frame as PCL's cloud, converted on first use.
  static const Cloud::Ptr& cloud(FrameContext& context);
  static FrameContext::Impl& impl(FrameContext& context) { return *context.impl_; }
  static const FrameContext::Impl& impl(const FrameContext& context) { return *context.impl_; }
};

}  // namespace detail
}  // namespace scenekb::perception
