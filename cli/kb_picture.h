// The world model drawn over a camera's image, in the style of the paper's Fig. 3: each
// object's box as the camera sees it, with its id and confidence, seen, out of view and
// remembered objects apart, and the relations listed.
#pragma once

#include <string>

#include "scenekb/kb/observations.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::cli {

/// What write_annotated() draws for `model` on a frame taken from `camera` (world frame)
/// with `intrinsics`: an outline per object whose box has at least two corners in front of
/// the camera, and `heading` then the relations as notes.
[[nodiscard]] perception::Annotation kb_annotation(const kb::WorldModel& model,
                                                   const kb::CameraPose& camera,
                                                   const perception::Intrinsics& intrinsics,
                                                   const std::string& heading);

}  // namespace scenekb::cli
