#include "frame_context.h"

#include "segment_objects.h"
#include "table_plane.h"

namespace scenekb::perception {

FrameContext::FrameContext(const RgbdFrame& frame, double t, const SegmenterOptions& table_options)
    : impl_(std::make_unique<Impl>()) {
  impl_->frame = &frame;
  impl_->t = t;
  impl_->table_options = table_options;
}

FrameContext::~FrameContext() = default;

const RgbdFrame& FrameContext::frame() const { return *impl_->frame; }
double FrameContext::time() const { return impl_->t; }
const kb::CameraPose& FrameContext::camera() const { return impl_->camera; }
const Eigen::Isometry3d& FrameContext::world_from_camera() const {
  return impl_->world_from_camera;
}

void FrameContext::set_camera(const kb::CameraPose& camera) {
  impl_->camera = camera;
  impl_->world_from_camera = camera.world_from_camera();
}

const std::optional<Table>& FrameContext::table() {
  if (!impl_->table)
    impl_->table = detail::find_table(*detail::FrameContextAccess::cloud(*this), frame(),
                                      impl_->table_options);
  return *impl_->table;
}

const std::optional<Table>* FrameContext::fitted_table() const {
  return impl_->table ? &*impl_->table : nullptr;
}

const std::vector<FoundSegment>* FrameContext::segments() const {
  return impl_->segments ? &*impl_->segments : nullptr;
}

const std::vector<Detection>* FrameContext::detections(std::string_view source) const {
  auto it = impl_->detections.find(source);
  return it == impl_->detections.end() ? nullptr : &it->second;
}

void FrameContext::add_segments(std::vector<FoundSegment> segments) {
  if (!impl_->segments) impl_->segments.emplace();
  impl_->segments->insert(impl_->segments->end(), std::make_move_iterator(segments.begin()),
                          std::make_move_iterator(segments.end()));
}

void FrameContext::add_detections(std::string_view source, std::vector<Detection> detections) {
  std::vector<Detection>& kept = impl_->detections[std::string(source)];
  kept.insert(kept.end(), std::make_move_iterator(detections.begin()),
              std::make_move_iterator(detections.end()));
}

namespace detail {

const Cloud::Ptr& FrameContextAccess::cloud(FrameContext& context) {
  FrameContext::Impl& impl = *context.impl_;
  if (!impl.cloud) impl.cloud = to_pcl(*impl.frame);
  return impl.cloud;
}

}  // namespace detail
}  // namespace scenekb::perception
