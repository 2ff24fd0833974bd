#include "eval/detection_score.h"

#include <algorithm>
#include <limits>

namespace scenekb::perception {

double intersection_over_union(const ImageBox& a, const ImageBox& b) {
  const double x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const double x1 = std::min(a.x + a.width, b.x + b.width),
               y1 = std::min(a.y + a.height, b.y + b.height);
  if (x1 <= x0 || y1 <= y0) return 0;
  const double inter = (x1 - x0) * (y1 - y0);
  const double total = a.width * a.height + b.width * b.height - inter;
  return total > 0 ? inter / total : 0;
}

ImageBox projected_box(const TriangleMesh& mesh, const Eigen::Isometry3d& camera_from_model,
                       const Intrinsics& intrinsics) {
  const Intrinsics& k = intrinsics;
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (const Eigen::Vector3f& vertex : mesh.vertices) {
    const Eigen::Vector3d p = camera_from_model * vertex.cast<double>();
    if (!(p.z() > 0)) continue;
    const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  if (u1 < u0) return {};
  return {u0, v0, u1 - u0, v1 - v0};
}

double DetectionScore::precision() const {
  const int claimed = true_positives + false_positives;
  return claimed == 0 ? 1.0 : static_cast<double>(true_positives) / claimed;
}

double DetectionScore::recall() const {
  const int all = true_positives + missed;
  return all == 0 ? 1.0 : static_cast<double>(true_positives) / all;
}

DetectionScore score_detections(std::vector<LabelledBox> detections,
                                const std::vector<LabelledBox>& truth, double min_iou) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const LabelledBox& a, const LabelledBox& b) { return a.score > b.score; });
  DetectionScore s;
  s.found.assign(truth.size(), false);
  for (const LabelledBox& d : detections) {
    int best = -1;
    double best_iou = min_iou;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      if (s.found[k] || truth[k].label != d.label) continue;
      const double overlap = intersection_over_union(d.box, truth[k].box);
      if (overlap >= best_iou) {
        best_iou = overlap;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) {
      ++s.false_positives;
    } else {
      s.found[static_cast<std::size_t>(best)] = true;
      ++s.true_positives;
    }
  }
  s.missed = static_cast<int>(std::count(s.found.begin(), s.found.end(), false));
  return s;
}

}  // namespace scenekb::perception
