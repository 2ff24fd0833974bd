// Image files (through OpenCV): a registered depth + colour pair read as a frame, and a frame
// written as pictures with what perception found drawn on it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenekb/engine/option_problems.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/rgbd_frame.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::perception {

/// The camera of an image pair; the image size comes from the files.
struct PinholeCamera {
  double fx = 525.0, fy = 525.0;
  std::optional<Eigen::Vector2d> principal_point;  // none: the image's centre
  double depth_scale = 0.001;  // metres per unit of a 16-bit depth image (millimetres)

  /// Focal lengths and the depth scale that are not positive and finite, a principal point
  /// that is not finite, by name.
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// Reads a depth image (16-bit in `depth_scale` units, or float metres; 0 is no depth) and
/// its registered colour image (8-bit; PNG, TIFF, JPEG ...) of the same size.
/// @throws PerceptionError naming the file that cannot be read or does not fit the other;
/// engine::InvalidOptions for a camera with a problem (PinholeCamera::validate()).
RgbdFrame read_rgbd_images(const std::string& depth_path, const std::string& color_path,
                           const PinholeCamera& camera = {});

/// Reads a colour image alone (8-bit; PNG, TIFF, JPEG ...) as a frame without depth (every
/// point NaN): what colour-gradient LINE-MOD needs. @throws PerceptionError naming the file.
RgbdFrame read_color_image(const std::string& color_path, const PinholeCamera& camera = {});

/// Writes an organized frame as the pair read_rgbd_images reads: depth as 16-bit PNG (or
/// TIFF) in `depth_scale` units, colour as 8-bit. @throws PerceptionError naming the file.
void write_rgbd_images(const std::string& depth_path, const std::string& color_path,
                       const RgbdFrame& frame, double depth_scale = 0.001);

/// What write_annotated() draws on a frame's colour image.
struct Annotation {
  /// Outlined, each in a colour of its own, with its id.
  std::vector<FoundSegment> segments;
  /// Their boxes, with the model's name and the similarity.
  std::vector<Detection> detections;
  /// Text at a pixel: a world model's object id where the object is, say.
  struct Label {
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
    std::string text;
  };
  std::vector<Label> labels;
  /// A polygon (its convex hull is drawn) with text at its top: a world model's object as
  /// the camera would see its box, say. The style tells apart objects seen on this frame,
  /// those believed there but not seen (covered, or out of the image), and remembered ones.
  struct Outline {
    enum class Style { kSeen, kUnseen, kRemembered };
    std::vector<Eigen::Vector2d> points;
    Style style = Style::kSeen;
    std::string text;
  };
  std::vector<Outline> outlines;
  /// Lines of text in the top left corner: the relations, say.
  std::vector<std::string> notes;
};

/// Writes the frame's colour image with the annotation drawn on it. Unorganized frames have
/// no image. @throws PerceptionError if the frame is not organized or the file cannot be
/// written; std::invalid_argument for a frame with a frame_problem().
void write_annotated(const std::string& path, const RgbdFrame& frame, const Annotation& annotation);

}  // namespace scenekb::perception
