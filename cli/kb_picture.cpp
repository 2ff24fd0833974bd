#include "kb_picture.h"

#include <cstdio>

namespace scenekb::cli {

perception::Annotation kb_annotation(const kb::WorldModel& model, const kb::CameraPose& camera,
                                     const perception::Intrinsics& intrinsics,
                                     const std::string& heading) {
  using Style = perception::Annotation::Outline::Style;
  perception::Annotation a;
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera().inverse();
  for (const kb::ObjectState& o : model.objects()) {
    perception::Annotation::Outline outline;
    outline.style = !o.in_scene ? Style::kRemembered : o.in_view ? Style::kSeen : Style::kUnseen;
    const Eigen::Matrix3d rotation = o.orientation.normalized().toRotationMatrix();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign((corner & 1) != 0 ? 1 : -1, (corner & 2) != 0 ? 1 : -1,
                                 (corner & 4) != 0 ? 1 : -1);
      const Eigen::Vector3d world = o.position + rotation * (0.5 * o.extents.cwiseProduct(sign));
      if (auto pixel = intrinsics.project(camera_from_world * world))
        outline.points.push_back(*pixel);
    }
    if (outline.points.size() < 2) continue;
    char confidence[32];
    std::snprintf(confidence, sizeof confidence, " %.0f", o.confidence);
    outline.text = o.id + confidence + (o.in_scene ? "" : " (remembered)");
    a.outlines.push_back(std::move(outline));
  }
  if (!heading.empty()) a.notes.push_back(heading);
  for (const kb::Relation& r : model.relations()) a.notes.push_back(r.to_string());
  return a;
}

}  // namespace scenekb::cli
