#include "scenekb/perception/linemod.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd/linemod.hpp>

#include "cv_images.h"
#include "distinct_templates.h"
#include "linemod_region.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/synthetic_camera.h"
#include "template_checks.h"

namespace scenekb::perception {

namespace {

// What a searched region holds beyond the region asked for, each way: the crop's border
// changes the gradients (blur, Sobel, the pyramid's reflection, spreading) and normals
// within about 30 pixels of it.
constexpr int kRegionGuardPx = 32;

// What a template knows beyond LINE-MOD's features: the view it was taken from.
struct TemplateView {
  Eigen::Isometry3d camera_from_model = Eigen::Isometry3d::Identity();
  // The model's origin in the template's box, pixels from its top-left corner.
  Eigen::Vector2d centre_offset = Eigen::Vector2d::Zero();
  // How much farther the model's origin is than the median depth of its visible surface.
  double centre_behind_surface = 0;
};

// The camera at `distance` from the origin, at `azimuth` around z and `elevation` above the
// xy plane, looking at the origin with the image's "down" towards -z.
kb::CameraPose view_from(double azimuth_deg, double elevation_deg, double distance) {
  const double az = azimuth_deg * std::numbers::pi / 180,
               el = elevation_deg * std::numbers::pi / 180;
  const Eigen::Vector3d position =
      distance *
      Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d forward = -position.normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  kb::CameraPose pose;
  pose.position = position;
  pose.orientation = Eigen::Quaterniond(r).normalized();
  return pose;
}

cv::Mat to_hsv(const cv::Mat& bgr) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

// The normalised hue-saturation histogram of an HSV image's pixels under `mask` (all of
// them for an empty mask).
cv::Mat hs_histogram(const cv::Mat& hsv, const cv::Mat& mask, const RecognizerOptions& o) {
  const int channels[] = {0, 1};
  const int sizes[] = {o.hue_bins, o.saturation_bins};
  const float hue_range[] = {0, 180}, saturation_range[] = {0, 256};
  const float* ranges[] = {hue_range, saturation_range};
  cv::Mat histogram;
  cv::calcHist(&hsv, 1, channels, mask, histogram, 2, sizes, ranges);
  cv::normalize(histogram, histogram, 1.0, 0.0, cv::NORM_L1);
  return histogram;
}

void check(const RecognizerOptions& o) {
  engine::require_valid_options("RecognizerOptions", o.validate());
}

double iou(const Detection& a, const Detection& b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.width, b.x + b.width),
            y1 = std::min(a.y + a.height, b.y + b.height);
  if (x1 <= x0 || y1 <= y0) return 0;
  const double inter = static_cast<double>(x1 - x0) * (y1 - y0);
  return inter / (static_cast<double>(a.width) * a.height +
                  static_cast<double>(b.width) * b.height - inter);
}

double median(std::vector<float>& values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace

struct LinemodRecognizer::Impl {
  std::vector<ObjectModel> models;
  std::map<std::string, std::size_t> model_index;
  RecognizerOptions options;
  Intrinsics intrinsics;
  cv::Ptr<cv::linemod::Detector> detector;
  std::map<std::string, std::map<int, TemplateView>> views;  // by class, template id
  std::map<std::string, cv::Mat> histograms;
  // What a search needs of the detector, measured once it is trained or loaded: the
  // sampling step of each pyramid level and the largest template.
  std::vector<int> pyramid_steps;
  cv::Size largest_template;

  // The detector's sampling step T at each pyramid level.
  std::vector<int> detector_steps() const {
    std::vector<int> steps;
    steps.reserve(static_cast<std::size_t>(detector->pyramidLevels()));
    for (int level = 0; level < detector->pyramidLevels(); ++level)
      steps.push_back(detector->getT(level));
    return steps;
  }

  void measure_templates() {
    pyramid_steps = detector_steps();
    largest_template = cv::Size();
    for (const cv::String& id : detector->classIds())
      for (int t = 0; t < detector->numTemplates(id); ++t)
        for (const cv::linemod::Template& level : detector->getTemplates(id, t))
          largest_template = cv::Size(std::max(largest_template.width, level.width),
                                      std::max(largest_template.height, level.height));
  }

  void index_models() {
    if (models.empty()) throw std::invalid_argument("LinemodRecognizer: no models");
    for (std::size_t k = 0; k < models.size(); ++k) {
      if (!models[k].mesh)
        throw std::invalid_argument("LinemodRecognizer: model '" + models[k].name +
                                    "' has no mesh");
      if (!model_index.emplace(models[k].name, k).second)
        throw std::invalid_argument("LinemodRecognizer: two models are named '" + models[k].name +
                                    "'");
    }
  }

  // The detector's input images, of `region` of the frame (all of it when empty).
  std::vector<cv::Mat> sources(const RgbdFrame& frame, cv::Rect region = {}) const {
    std::vector<cv::Mat> s{detail::bgr_image(frame, region)};
    if (options.use_depth) s.push_back(detail::depth_image(frame, 0.001, region));
    return s;
  }

  void train(const ViewSphere& sphere) {
    RenderOptions clean;
    clean.noise_scale = 0;
    clean.edge_dropout = 0;
    clean.color_noise = 0;
    SyntheticCamera camera(intrinsics, clean);
    RenderedFrame view;
    const std::vector<int> steps = detector_steps();
    for (const ObjectModel& model : models) {
      TabletopScene scene;
      scene.table_size.reset();
      scene.objects.push_back({1, model.mesh, Eigen::Isometry3d::Identity(), model.rgb});
      cv::Mat histogram_sum;
      // Each view is quantized by a detector of its own, and only a template unlike the
      // model's others goes to the one that matches (distinct_templates.h).
      cv::linemod::Detector trainer(detector->getModalities(), steps);
      detail::DistinctTemplates distinct;
      for (double distance : sphere.distances_m)
        for (double elevation : sphere.elevations_deg)
          for (int a = 0; a < sphere.azimuths; ++a) {
            const kb::CameraPose pose = view_from(360.0 * a / sphere.azimuths, elevation, distance);
            camera.render(scene, pose, view);
            const int width = view.frame.width;
            cv::Mat mask(view.frame.height, width, CV_8UC1);
            std::vector<float> surface;
            int x0 = width, y0 = view.frame.height, x1 = -1, y1 = -1;
            for (int i = 0; i < static_cast<int>(view.object_at.size()); ++i) {
              const bool on = view.object_at[i] == 1;
              mask.at<std::uint8_t>(i / width, i % width) = on ? 255 : 0;
              if (!on) continue;
              surface.push_back(view.frame.points[i].z());
              x0 = std::min(x0, i % width);
              x1 = std::max(x1, i % width);
              y0 = std::min(y0, i / width);
              y1 = std::max(y1, i / width);
            }
            if (surface.empty()) continue;
            // The detector sees the object's surroundings only, cut as a search region is
            // (on the pyramid's grid, with the guard beyond which a crop's border changes
            // no gradient or normal): quantizing the whole frame cost most of training.
            const ImageRegion r =
                detail::searched_region({x0, y0, x1 - x0 + 1, y1 - y0 + 1}, width,
                                        view.frame.height, steps, 0, 0, kRegionGuardPx);
            // (The object is in the frame, so the region is never empty; were it so, an
            // empty rectangle would read as the whole frame to sources() but not to mask.)
            const cv::Rect crop = r.width > 0 && r.height > 0
                                      ? cv::Rect(r.x, r.y, r.width, r.height)
                                      : cv::Rect(0, 0, width, view.frame.height);
            const std::vector<cv::Mat> s = sources(view.frame, crop);
            const cv::Mat object = mask(crop).clone();
            cv::Rect box;
            const int trained = trainer.addTemplate(s, model.name, object, &box);
            if (trained < 0) continue;  // too few features in this view
            // Every view's colours count towards the model's histogram, a repeated one's too.
            const cv::Mat h = hs_histogram(to_hsv(s[0]), object, options);
            histogram_sum = histogram_sum.empty() ? h.clone() : histogram_sum + h;
            const std::vector<cv::linemod::Template>& parts =
                trainer.getTemplates(model.name, trained);
            if (!distinct.insert(parts)) continue;
            const int id = detector->addSyntheticTemplate(parts, model.name);
            TemplateView t;
            t.camera_from_model = pose.world_from_camera().inverse();
            // The camera looks at the origin: it projects to the principal point.
            t.centre_offset =
                Eigen::Vector2d(intrinsics.cx - (crop.x + box.x), intrinsics.cy - (crop.y + box.y));
            t.centre_behind_surface = distance - median(surface);
            views[model.name][id] = t;
          }
      if (histogram_sum.empty())
        throw std::invalid_argument("LinemodRecognizer: no view of model '" + model.name +
                                    "' gave a template (is it too small to see?)");
      cv::normalize(histogram_sum, histogram_sum, 1.0, 0.0, cv::NORM_L1);
      histograms[model.name] = histogram_sum;
    }
  }

  // A match's model, similarity and image box: all that suppression looks at.
  Detection boxed(const cv::linemod::Match& m) const {
    Detection d;
    d.model = m.class_id;
    d.similarity = m.similarity / 100.0;
    d.template_id = m.template_id;
    const std::vector<cv::linemod::Template>& t = detector->getTemplates(m.class_id, m.template_id);
    d.x = m.x;
    d.y = m.y;
    d.width = t.front().width;
    d.height = t.front().height;
    return d;
  }

  // The pose of a boxed match, from its template's view and the depth under the box (the
  // dearer part, done only for the matches suppression keeps).
  void place(Detection& d, const RgbdFrame& frame) const {
    const TemplateView& view = views.at(d.model).at(d.template_id);
    // The depth of the surface under the box, then the model's centre behind it.
    std::vector<float> depths;
    for (int v = std::max(0, d.y); v < std::min(frame.height, d.y + d.height); ++v)
      for (int u = std::max(0, d.x); u < std::min(frame.width, d.x + d.width); ++u) {
        const float z = frame.points[static_cast<std::size_t>(v) * frame.width + u].z();
        if (std::isfinite(z)) depths.push_back(z);
      }
    const Intrinsics& k = *frame.intrinsics;
    const double centre_u = d.x + view.centre_offset.x(), centre_v = d.y + view.centre_offset.y();
    const Eigen::Vector3d ray =
        Eigen::Vector3d((centre_u - k.cx) / k.fx, (centre_v - k.cy) / k.fy, 1.0).normalized();
    const double distance = depths.empty() ? view.camera_from_model.translation().norm()
                                           : median(depths) / ray.z() + view.centre_behind_surface;
    // The template saw the model along the optical axis; here it is along `ray`.
    const Eigen::Matrix3d turn =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray).toRotationMatrix();
    d.camera_from_model.linear() = turn * view.camera_from_model.linear();
    d.camera_from_model.translation() = ray * distance;
  }
};

engine::OptionProblems RecognizerOptions::validate() const {
  engine::OptionProblems p;
  const auto require = [&](bool ok, const char* field, const char* message) {
    if (!ok) p.push_back({field, message});
  };
  require(hue_bins >= 1 && hue_bins <= 180, "hue_bins", "must be in 1..180");
  require(saturation_bins >= 1 && saturation_bins <= 256, "saturation_bins", "must be in 1..256");
  require(min_hs_agreement >= -1 && min_hs_agreement <= 1, "min_hs_agreement",
          "must be in [-1, 1]");
  require(suppression_iou >= 0 && suppression_iou <= 1, "suppression_iou", "must be in [0, 1]");
  return p;
}

LinemodRecognizer::LinemodRecognizer(std::vector<ObjectModel> models, const ViewSphere& views,
                                     const Intrinsics& intrinsics, RecognizerOptions options)
    : impl_(std::make_unique<Impl>()) {
  check(options);
  if (views.azimuths < 1 || views.elevations_deg.empty() || views.distances_m.empty())
    throw std::invalid_argument("LinemodRecognizer: the view sphere has no views");
  impl_->models = std::move(models);
  impl_->options = options;
  impl_->intrinsics = intrinsics;
  impl_->index_models();
  impl_->detector =
      options.use_depth ? cv::linemod::getDefaultLINEMOD() : cv::linemod::getDefaultLINE();
  impl_->train(views);
  impl_->measure_templates();
}

LinemodRecognizer::LinemodRecognizer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

const LinemodRecognizer::Impl& LinemodRecognizer::impl() const {
  if (!impl_) throw std::logic_error("LinemodRecognizer: used after being moved from");
  return *impl_;
}
LinemodRecognizer::~LinemodRecognizer() = default;
LinemodRecognizer::LinemodRecognizer(LinemodRecognizer&&) noexcept = default;
LinemodRecognizer& LinemodRecognizer::operator=(LinemodRecognizer&&) noexcept = default;

const std::vector<ObjectModel>& LinemodRecognizer::models() const { return impl().models; }
const ObjectModel& LinemodRecognizer::model(const std::string& name) const {
  const auto found = impl().model_index.find(name);
  if (found == impl().model_index.end())
    throw std::out_of_range("LinemodRecognizer: no model '" + name + "'");
  return impl().models[found->second];
}
int LinemodRecognizer::templates() const { return impl().detector->numTemplates(); }

std::vector<Detection> LinemodRecognizer::detect(const RgbdFrame& frame, double threshold) const {
  return detect(frame, threshold, ImageRegion{0, 0, frame.width, frame.height});
}

std::vector<Detection> LinemodRecognizer::detect(const RgbdFrame& frame, double threshold,
                                                 const ImageRegion& region) const {
  if (!(threshold >= 0 && threshold <= 1))
    throw std::invalid_argument("LinemodRecognizer::detect: the threshold must be within 0..1");
  require_valid(frame, "LinemodRecognizer::detect");
  if (!frame.organized() || !frame.intrinsics)
    throw std::invalid_argument(
        "LinemodRecognizer::detect: needs an organized frame with intrinsics");
  const std::vector<int>& steps = impl().pyramid_steps;
  if (!detail::linemod_can_search(frame.width, frame.height, steps))
    throw std::invalid_argument(
        "LinemodRecognizer::detect: OpenCV's LINE-MOD cannot search a " +
        std::to_string(frame.width) + "x" + std::to_string(frame.height) +
        " image: at every pyramid level its width must be a multiple of 16 and of the "
        "level's sampling step, its height of the step");
  // A conservative bound: a template larger than the image cannot match anywhere in it.
  const cv::Size largest = impl().largest_template;
  if (frame.width < largest.width || frame.height < largest.height)
    throw std::invalid_argument(
        "LinemodRecognizer::detect: the frame (" + std::to_string(frame.width) + "x" +
        std::to_string(frame.height) + ") is smaller than the largest template (" +
        std::to_string(largest.width) + "x" + std::to_string(largest.height) + ")");
  const int border = detail::linemod_refinement_border(steps);
  const ImageRegion r =
      detail::searched_region(region, frame.width, frame.height, steps, largest.width + border,
                              largest.height + border, kRegionGuardPx);
  if (r.width <= 0 || r.height <= 0) return {};
  const cv::Rect searched(r.x, r.y, r.width, r.height);
  const std::vector<cv::Mat> sources = impl().sources(frame, searched);
  std::vector<cv::linemod::Match> matches;
  impl().detector->match(sources, static_cast<float>(threshold * 100.0), matches);
  // Best first; ties in a fixed order, so that which of two overlapping matches is kept
  // does not depend on OpenCV's order.
  std::sort(matches.begin(), matches.end(), [](const auto& a, const auto& b) {
    return std::tie(b.similarity, a.class_id, a.template_id, a.y, a.x) <
           std::tie(a.similarity, b.class_id, b.template_id, b.y, b.x);
  });
  std::vector<Detection> kept;
  for (cv::linemod::Match m : matches) {
    m.x += searched.x;  // from the searched region's pixels to the image's
    m.y += searched.y;
    Detection d = impl().boxed(m);
    const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return k.model == d.model && iou(k, d) > impl().options.suppression_iou;
    });
    if (overlaps) continue;
    impl().place(d, frame);
    kept.push_back(std::move(d));
  }
  return kept;
}

std::vector<Detection> LinemodRecognizer::detect_with_hs(const RgbdFrame& frame,
                                                         double threshold) const {
  return accept_by_hs(frame, detect(frame, threshold));
}

std::vector<Detection> LinemodRecognizer::accept_by_hs(const RgbdFrame& frame,
                                                       std::vector<Detection> detections) const {
  require_valid(frame, "LinemodRecognizer::accept_by_hs");
  if (!frame.organized())
    throw std::invalid_argument("LinemodRecognizer::accept_by_hs: needs an organized frame");
  if (detections.empty()) return {};
  // Each detection's histogram is of its box alone: the boxes' union is converted, once.
  // The box is clipped to the image in 64 bits: a caller's box may reach past int's range.
  auto box_of = [&](const Detection& d) {
    const long long x0 = std::max<long long>(d.x, 0), y0 = std::max<long long>(d.y, 0);
    const long long x1 = std::min<long long>(static_cast<long long>(d.x) + d.width, frame.width);
    const long long y1 = std::min<long long>(static_cast<long long>(d.y) + d.height, frame.height);
    if (x1 <= x0 || y1 <= y0) return cv::Rect();
    return cv::Rect(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
                    static_cast<int>(y1 - y0));
  };
  cv::Rect all;
  for (const Detection& d : detections) all |= box_of(d);
  if (all.empty()) return {};
  const cv::Mat hsv = to_hsv(detail::bgr_image(frame, all));
  std::vector<Detection> accepted;
  for (Detection& d : detections) {
    const cv::Rect box = box_of(d);
    if (box.empty()) continue;
    const cv::Mat h = hs_histogram(hsv(box - all.tl()), cv::Mat(), impl().options);
    const auto model = impl().histograms.find(d.model);
    if (model == impl().histograms.end())
      throw std::invalid_argument("LinemodRecognizer::accept_by_hs: no model '" + d.model + "'");
    d.hs_agreement = cv::compareHist(h, model->second, cv::HISTCMP_CORREL);
    if (*d.hs_agreement >= impl().options.min_hs_agreement) accepted.push_back(std::move(d));
  }
  return accepted;
}

void LinemodRecognizer::save(const std::string& path) const {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw PerceptionError(path, "cannot write it");
    impl().detector->write(fs);
    fs << "use_depth" << static_cast<int>(impl().options.use_depth);
    fs << "classes"
       << "[";
    for (const ObjectModel& m : impl().models) {
      fs << "{";
      impl().detector->writeClass(m.name, fs);
      fs << "}";
    }
    fs << "]";
    fs << "views"
       << "[";
    for (const auto& [name, by_id] : impl().views)
      for (const auto& [id, v] : by_id) {
        cv::Mat pose(4, 4, CV_64F);
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) pose.at<double>(r, c) = v.camera_from_model.matrix()(r, c);
        fs << "{"
           << "class" << name << "id" << id << "pose" << pose << "cx" << v.centre_offset.x() << "cy"
           << v.centre_offset.y() << "behind" << v.centre_behind_surface << "}";
      }
    fs << "]";
    fs << "histograms"
       << "[";
    for (const auto& [name, h] : impl().histograms)
      fs << "{"
         << "class" << name << "h" << h << "}";
    fs << "]";
  } catch (const cv::Exception& e) {
    throw PerceptionError(path, e.what());
  }
}

LinemodRecognizer LinemodRecognizer::load(const std::string& path, std::vector<ObjectModel> models,
                                          RecognizerOptions options) {
  check(options);
  auto impl = std::make_unique<Impl>();
  impl->models = std::move(models);
  impl->index_models();
  try {
    detail::check_template_text(path);
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw PerceptionError(path, "cannot read it as templates");
    const cv::FileNode use_depth = fs["use_depth"];
    if (!use_depth.isInt() ||
        (static_cast<int>(use_depth) != 0 && static_cast<int>(use_depth) != 1))
      throw PerceptionError(path, "'use_depth' must be 0 or 1");
    options.use_depth = static_cast<int>(use_depth) != 0;
    impl->options = options;
    detail::check_detector_node(fs.root(), options.use_depth, path);
    impl->detector = cv::makePtr<cv::linemod::Detector>();
    impl->detector->read(fs.root());
    std::set<std::string> classes;
    for (const cv::FileNode& c : fs["classes"]) {
      const std::string name = impl->detector->readClass(c);
      if (!classes.insert(name).second)
        throw PerceptionError(path, "has class '" + name + "' twice");
    }
    detail::check_templates(*impl->detector, path);
    impl->measure_templates();
    for (const cv::FileNode& v : fs["views"]) {
      TemplateView t;
      t.camera_from_model = detail::view_pose(v["pose"], path);
      t.centre_offset = Eigen::Vector2d(detail::finite_number(v["cx"], "cx", 1e4, path),
                                        detail::finite_number(v["cy"], "cy", 1e4, path));
      t.centre_behind_surface = detail::finite_number(v["behind"], "behind", 10, path);
      impl->views[static_cast<std::string>(v["class"])][static_cast<int>(v["id"])] = t;
    }
    for (const cv::FileNode& h : fs["histograms"])
      impl->histograms[static_cast<std::string>(h["class"])] =
          detail::histogram(h["h"], options.hue_bins, options.saturation_bins, path);
    for (const ObjectModel& m : impl->models) {
      if (classes.count(m.name) == 0 || impl->histograms.count(m.name) == 0)
        throw PerceptionError(path, "has no templates for model '" + m.name + "'");
    }
    for (const std::string& c : classes) {
      if (impl->model_index.count(c) == 0)
        throw PerceptionError(path, "has templates of '" + c + "', which is not among the models");
      const int n = impl->detector->numTemplates(c);
      for (int id = 0; id < n; ++id)
        if (impl->views[c].count(id) == 0)
          throw PerceptionError(path,
                                "template " + std::to_string(id) + " of '" + c + "' has no view");
    }
  } catch (const cv::Exception& e) {
    throw PerceptionError(path, e.what());
  } catch (const std::length_error& e) {
    // OpenCV's reader sizes a string by what a garbled file claims (found by fuzzing).
    throw PerceptionError(path, std::string("cannot read it as templates: ") + e.what());
  }
  return LinemodRecognizer(std::move(impl));
}

}  // namespace scenekb::perception
