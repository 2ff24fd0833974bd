// Recognising known objects with LINE-MOD (OpenCV's cv::linemod: quantized colour gradients
// and, optionally, depth normals), trained from views of each object's mesh rendered by the
// synthetic camera over a sphere of viewpoints; and LINE-MOD&HS, which accepts a match only
// if the hue-saturation histogram under it agrees with the model's (what tells a red block
// from a green one: their gradients are the same).
//
//     perception::LinemodRecognizer recognizer(models);     // renders and trains
//     recognizer.save("templates.yml.gz");
//     for (const perception::Detection& d : recognizer.detect(frame, 0.95)) ...
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "scenekb/engine/option_problems.h"
#include "scenekb/kb/observations.h"
#include "scenekb/perception/mesh.h"
#include "scenekb/perception/rgbd_frame.h"

namespace scenekb::perception {

/// A known object: its name (LINE-MOD's class id), the attributes a recognition reports, and
/// its shape.
struct ObjectModel {
  std::string name;  // unique, e.g. "cube_red"
  std::string type, color, size, shape;
  std::shared_ptr<const TriangleMesh> mesh;           // model frame: centred, metres
  Rgb rgb{200, 200, 200};                             // for a mesh without vertex colours
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();  // of its box, for kb::Recognition
};

/// Where the training views are taken from: every azimuth step at each elevation (above the
/// table's plane) and distance, the camera looking at the object's centre.
struct ViewSphere {
  int azimuths = 12;
  std::vector<double> elevations_deg{30.0, 50.0, 70.0};
  std::vector<double> distances_m{0.8, 1.1};
};

struct RecognizerOptions {
  /// LINE-MOD proper (gradients and depth normals), or colour gradients only (LINE), for
  /// images without depth.
  bool use_depth = true;
  /// LINE-MOD&HS: the least histogram correlation (OpenCV's HISTCMP_CORREL, -1..1) between
  /// a match's region and its model for the match to be accepted.
  double min_hs_agreement = 0.5;
  int hue_bins = 30, saturation_bins = 32;
  /// Matches of the same model whose boxes overlap by more than this (intersection over
  /// union, 0..1) are one detection: the best is kept. 1 keeps every match.
  double suppression_iou = 0.3;

  /// Every option out of range, by name (engine/option_problems.h).
  [[nodiscard]] engine::OptionProblems validate() const;
};

/// A rectangle of an image's pixels: columns x .. x + width - 1, rows y .. y + height - 1.
struct ImageRegion {
  int x = 0, y = 0, width = 0, height = 0;
};

struct Detection {
  std::string model;      // ObjectModel::name
  double similarity = 0;  // LINE-MOD's, 0..1
  int template_id = 0;
  int x = 0, y = 0, width = 0, height = 0;  // the matched template's box in the image
  /// The pose of the model in the camera frame: the template's view, placed where the
  /// match's centre is, at the depth the frame has there.
  Eigen::Isometry3d camera_from_model = Eigen::Isometry3d::Identity();
  /// LINE-MOD&HS only: the histogram correlation with the model.
  std::optional<double> hs_agreement;
};

class LinemodRecognizer {
 public:
  /// Renders every model from every view of `views` and trains LINE-MOD on the renderings.
  /// @throws std::invalid_argument for no models, a model without a mesh, two models of
  /// one name, or options out of range (hue_bins 1..180, saturation_bins 1..256,
  /// min_hs_agreement -1..1, suppression_iou 0..1), named in the message.
  explicit LinemodRecognizer(std::vector<ObjectModel> models, const ViewSphere& views = {},
                             const Intrinsics& intrinsics = {}, RecognizerOptions options = {});
  ~LinemodRecognizer();
  /// A moved-from recognizer may only be destroyed or assigned to: any other call throws
  /// std::logic_error.
  LinemodRecognizer(LinemodRecognizer&&) noexcept;
  LinemodRecognizer& operator=(LinemodRecognizer&&) noexcept;

  /// Writes the trained templates, their poses and the models' histograms (OpenCV
  /// FileStorage: YAML, .gz for compressed). @throws PerceptionError naming the file.
  void save(const std::string& path) const;
  /// Reads what save() wrote. The models give the attributes and shapes, by name; every
  /// model must be in the file and every class of the file among the models.
  /// @throws PerceptionError naming the file; std::invalid_argument for options out of
  /// range, as the constructor.
  static LinemodRecognizer load(const std::string& path, std::vector<ObjectModel> models,
                                RecognizerOptions options = {});

  /// LINE-MOD matches of at least `threshold` similarity (0..1; the paper's default is
  /// 0.95), the best per place. Needs an organized frame with intrinsics.
  [[nodiscard]] std::vector<Detection> detect(const RgbdFrame& frame, double threshold) const;
  /// detect() looking only at `region` of the image, widened by 32 pixels each way, grown
  /// to hold the largest template with the border OpenCV's refinement keeps, and to the
  /// smallest size OpenCV's LINE-MOD can search, its corner on the pyramid's grid (80
  /// pixels for OpenCV's defaults; 160 x 160 at the least, for templates up to 80 px). The
  /// cost falls with the area. A match in the region lies in the image, and where it is
  /// away from the region's border it is the whole image's. A region with no pixel in the
  /// image finds nothing.
  /// @throws std::invalid_argument (both overloads) for a threshold outside 0..1 (NaN
  /// included), a frame smaller than the largest template, or of a size OpenCV's LINE-MOD cannot
  /// search (linemod_region.h: at every pyramid level a width that is a multiple of 16 and of the
  /// level's step; 640 x 480 and 320 x 240 are fine).
  [[nodiscard]] std::vector<Detection> detect(const RgbdFrame& frame, double threshold,
                                              const ImageRegion& region) const;
  /// LINE-MOD&HS: those of detect() whose region's hue-saturation histogram agrees with the
  /// model's.
  [[nodiscard]] std::vector<Detection> detect_with_hs(const RgbdFrame& frame,
                                                      double threshold) const;
  /// The HS test alone: those of `detections` (of detect() on the same frame) that pass it,
  /// each with its hs_agreement. What detect_with_hs() does after matching. A box is
  /// clipped to the image; one with no pixel in it is not accepted.
  [[nodiscard]] std::vector<Detection> accept_by_hs(const RgbdFrame& frame,
                                                    std::vector<Detection> detections) const;

  [[nodiscard]] const std::vector<ObjectModel>& models() const;
  /// The model of that name. @throws std::out_of_range if there is none.
  [[nodiscard]] const ObjectModel& model(const std::string& name) const;
  [[nodiscard]] int templates() const;

 private:
  struct Impl;
  explicit LinemodRecognizer(std::unique_ptr<Impl> impl);
  /// The state. @throws std::logic_error if moved from.
  [[nodiscard]] const Impl& impl() const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scenekb::perception
