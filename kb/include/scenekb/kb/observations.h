// What perception reports, as plain data: the inputs of the world model. No PCL or OpenCV:
// perception/ fills these in, and so can any other detector (through the JSON-lines stream of
// observation_stream.h).
//
// Frames: the world (table) frame, metres, z up, the table top at z = 0; orientations are
// unit quaternions; extents are full edge lengths; times are seconds.
#pragma once

#include <optional>
#include <string>
#include <variant>

#include <Eigen/Geometry>

namespace scenekb::kb {

/// A recognised object: a detector's match of a known model.
struct Recognition {
  std::string source;             // the detector's name, e.g. a perception source's
  std::string type;               // e.g. "cube"
  std::string color = "unknown";  // e.g. "red"; "unknown" when the source cannot tell
  std::string size = "unknown";   // e.g. "small"
  std::string shape = "unknown";  // e.g. "box"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // the box's centre
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
  double similarity = 0;  // 0..1
};

/// A cluster of points above the table, from depth segmentation.
struct Segment {
  std::string source;  // the segmenter's name; may be empty
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // of its oriented box
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
  long points = 0;
  Eigen::Vector3d hsv = Eigen::Vector3d::Zero();  // mean colour: hue in degrees, s and v 0..1
};

/// Where the camera is (the head pans and tilts). It looks along its own +z axis, x right,
/// y down.
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::optional<double> horizontal_fov_deg;  // full angles; Kinect-like when not given
  std::optional<double> vertical_fov_deg;

  /// The pose as a rigid transform from camera to world coordinates (the orientation is
  /// normalised first, so a quaternion off unit length still gives a rotation).
  [[nodiscard]] Eigen::Isometry3d world_from_camera() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = orientation.normalized().toRotationMatrix();
    t.translation() = position;
    return t;
  }
};

/// The end of a frame: time passes, unseen objects may lose confidence.
struct Tick {};

/// The variant's order is the order the world model takes a frame's observations in: the
/// camera, the recognitions, the segments, the tick.
struct Observation {
  double t = 0;
  std::variant<CameraPose, Recognition, Segment, Tick> what;
};

/// Why the world model cannot take `observation`, or empty if it can: a number that is not
/// finite (the time too), a zero quaternion or one too large to normalise, a negative extent,
/// a similarity outside 0..1, a segment of fewer than 1 or more than 10^15 points or with a
/// colour outside its ranges (hue 0..360 degrees, saturation and value 0..1), a field of
/// view outside (0, 180) degrees, an empty source, type, colour, size or shape of a
/// recognition (`unknown` is the word for what a source cannot tell).
[[nodiscard]] std::string observation_problem(const Observation& observation);

}  // namespace scenekb::kb
