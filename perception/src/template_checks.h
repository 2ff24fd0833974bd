// Checks of a saved template file, so that a damaged or hand-edited one is refused with
// its name instead of crashing OpenCV: cv::linemod reads whatever the file says (a T of 0,
// a feature label of 100000, a template of negative width) and then divides by it or
// indexes with it when matching.
#pragma once

#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/rgbd/linemod.hpp>

namespace scenekb::perception::detail {

/// Before cv::FileStorage opens it: in the file's text (inflated first when it is gzip, as
/// OpenCV reads it), a line beginning with "---" must be a document marker alone. OpenCV's
/// reader never ends on two lines such as "----a" and "----b" (found by the inputs fuzzer;
/// gzipped, they hung it too); its writer writes only "---".
/// @throws PerceptionError at the line, or for a gzip file that does not inflate.
void check_template_text(const std::string& path);

/// Before cv::linemod::Detector::read: the pyramid levels (1..4), one T per level (1..16),
/// and the modalities `use_depth` implies (ColorGradient, then DepthNormal).
/// @throws PerceptionError naming `path`.
void check_detector_node(const cv::FileNode& root, bool use_depth, const std::string& path);

/// After the classes are read: every template has one part per modality and level, a size
/// of 1..4096 pixels, and features inside it with labels 0..7.
void check_templates(const cv::linemod::Detector& detector, const std::string& path);

/// A number of the file that must be there, finite and within +-bound.
double finite_number(const cv::FileNode& node, const char* name, double bound,
                     const std::string& path);

/// A view's pose: a 4x4 matrix of doubles, a rotation and a translation, finite.
Eigen::Isometry3d view_pose(const cv::FileNode& node, const std::string& path);

/// A model's hue-saturation histogram: float, hue_bins x saturation_bins, finite, >= 0.
cv::Mat histogram(const cv::FileNode& node, int hue_bins, int saturation_bins,
                  const std::string& path);

}  // namespace scenekb::perception::detail
