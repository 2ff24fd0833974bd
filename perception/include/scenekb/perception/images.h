// Image files (through OpenCV): a registered depth + colour pair read as a frame, and a frame
// written as pictures with what perception found drawn on it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenekb/perception/frame_relations.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception {

/// The camera of an image pair; the image size comes from the files.
struct PinholeCamera {
  double fx = 525.0, fy = 525.0;
  std::optional<Eigen::Vector2d> principal_point;  // none: the image's centre
  double depth_scale = 0.001;  // metres per unit of a 16-bit depth image (millimetres)
};

/// Reads a depth image (16-bit in `depth_scale` units, or float metres; 0 is no depth) and
/// its registered colour image (8-bit; PNG, TIFF, JPEG ...) of the same size.
/// @throws PerceptionError naming the file that cannot be read or does not fit the other.
RgbdFrame read_rgbd_images(const std::string& depth_path, const std::string& color_path,
                           const PinholeCamera& camera = {});

/// Reads a colour image alone (8-bit; PNG, TIFF, JPEG ...) as a frame without depth (every
/// point NaN): what colour-gradient LINE-MOD needs. @throws PerceptionError naming the file.
RgbdFrame read_color_image(const std::string& color_path, const PinholeCamera& camera = {});

/// Writes an organized frame as the pair read_rgbd_images reads: depth as 16-bit PNG (or
/// TIFF) in `depth_scale` units, colour as 8-bit. @throws PerceptionError naming the file.
void write_rgbd_images(const std::string& depth_path, const std::string& color_path,
                       const RgbdFrame& frame, double depth_scale = 0.001);

/// Writes the frame's colour image with each segment's outline and id, each recognition's
/// box and model name, and the relations listed in a corner. Unorganized frames have no
/// image. @throws PerceptionError if the frame is not organized or the file cannot be
/// written.
void write_annotated(const std::string& path, const RgbdFrame& frame,
                     const Segmentation& segmentation,
                     const std::vector<SegmentRelation>& relations,
                     const std::vector<Detection>& recognitions = {});

}  // namespace scenekb::perception
