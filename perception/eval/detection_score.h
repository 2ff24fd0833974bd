// Scoring recognitions against ground truth by their boxes in the image, as detection
// benchmarks (BOP, PASCAL) do: a detection is right when it names the right object and its
// box overlaps that object's by at least an intersection over union; each object is
// claimed by its best detection only, so a second detection of it is a false positive.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/perception/mesh.h"
#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

struct ImageBox {
  double x = 0, y = 0, width = 0, height = 0;  // pixels; (x, y) the top-left corner
};

/// Intersection over union; 0 for boxes that do not overlap or have no area.
double intersection_over_union(const ImageBox& a, const ImageBox& b);

/// The box of the mesh's vertices seen through the pinhole camera in pose `camera_from_model`
/// (vertices behind the camera are left out), not clipped to the image.
ImageBox projected_box(const TriangleMesh& mesh, const Eigen::Isometry3d& camera_from_model,
                       const Intrinsics& intrinsics);

struct LabelledBox {
  std::string label;  // what it is: a model's name, or what the scoring compares
  ImageBox box;
  double score = 0;  // detections: higher is surer; unused for the truth
};

struct DetectionScore {
  int true_positives = 0, false_positives = 0, missed = 0;
  /// Per truth, in its order: whether a detection claimed it.
  std::vector<bool> found;
  [[nodiscard]] double precision() const;  // 1 when there are no detections
  [[nodiscard]] double recall() const;     // 1 when there is no truth
};

/// Greedy matching, surest detection first: each takes the unclaimed truth of its label that
/// it overlaps most, if that overlap is at least `min_iou`.
DetectionScore score_detections(std::vector<LabelledBox> detections,
                                const std::vector<LabelledBox>& truth, double min_iou = 0.5);

}  // namespace scenekb::perception
