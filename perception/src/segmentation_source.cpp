#include "scenekb/perception/segmentation_source.h"

#include "frame_context.h"
#include "segment_objects.h"

namespace scenekb::perception {

namespace {

// A segment of the fitted table's frame, in the world frame of `world_from_table`.
kb::Segment in_world(const kb::Segment& segment, const Eigen::Isometry3d& world_from_table) {
  kb::Segment s = segment;
  s.centroid = world_from_table * segment.centroid;
  s.orientation = Eigen::Quaterniond(world_from_table.linear() *
                                     segment.orientation.normalized().toRotationMatrix())
                      .normalized();
  return s;
}

}  // namespace

SegmentationSource::SegmentationSource(SegmenterOptions options, std::string name)
    : options_(options), name_(std::move(name)) {
  detail::check(options_);
}

std::vector<kb::Observation> SegmentationSource::observe(FrameContext& context) {
  const std::optional<Table>& table = context.table();
  if (!table) return {};
  std::vector<FoundSegment> segments = detail::segment_objects(
      detail::FrameContextAccess::cloud(context), context.frame(), *table, options_);
  const Eigen::Isometry3d world_from_table =
      context.world_from_camera() * table->table_from_camera.inverse();
  std::vector<kb::Observation> out;
  out.reserve(segments.size());
  for (const FoundSegment& s : segments) {
    kb::Segment g = in_world(s.segment, world_from_table);
    g.source = name_;
    out.push_back({context.time(), std::move(g)});
  }
  context.add_segments(std::move(segments));
  return out;
}

}  // namespace scenekb::perception
