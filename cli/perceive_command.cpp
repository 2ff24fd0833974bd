#include "perceive_command.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <system_error>

#include "option_flags.h"
#include "output_paths.h"
#include "scenekb/engine/errors.h"
#include "scenekb/engine/syntax.h"
#include "scenekb/kb/json_export.h"
#include "scenekb/kb/observation_stream.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/linemod_source.h"
#include "scenekb/perception/model_file.h"
#include "scenekb/perception/pcd.h"
#include "scenekb/perception/perception.h"
#include "scenekb/perception/segmentation.h"
#include "validators.h"

namespace scenekb::cli {

namespace {

namespace sp = scenekb::perception;
using Json = nlohmann::ordered_json;

Json array3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Json quaternion(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

// A recognition as the source reported it: where in the image and in the camera's frame
// (the detection), and what the world model was told (the observation, in the table frame).
struct Recognized {
  sp::Detection detection;
  kb::Recognition recognition;
};

// The detections of `source` and its recognitions among the frame's observations, in the
// same order (linemod_source.h): one each, or the source broke its contract.
std::vector<Recognized> recognized(const sp::FrameResult& result, const std::string& source) {
  std::vector<Recognized> out;
  const std::vector<sp::Detection>& detections = result.detections_of(source);
  std::size_t next = 0;
  for (const kb::Observation& o : result.observations) {
    const auto* r = std::get_if<kb::Recognition>(&o.what);
    if (r == nullptr || r->source != source) continue;
    SCENEKB_DEMAND(next < detections.size(), "a source reported more recognitions than detections");
    out.push_back({detections[next++], *r});
  }
  SCENEKB_DEMAND(next == detections.size(), "a source reported more detections than recognitions");
  return out;
}

Json table_json(const std::optional<sp::Table>& table) {
  if (!table) return nullptr;
  return {{"plane", {table->plane[0], table->plane[1], table->plane[2], table->plane[3]}},
          {"inliers", table->inliers.size()},
          {"camera_in_table",
           {{"position", array3(table->camera_pose.position)},
            {"orientation", quaternion(table->camera_pose.orientation)}}}};
}

Json to_json(const sp::FrameResult& result, const std::vector<Recognized>& recognitions,
             const kb::WorldModel& model, const std::string& input) {
  Json out;
  out["input"] = input;
  out["table"] = table_json(result.table);
  out["segments"] = Json::array();
  for (const sp::FoundSegment& f : result.segments) {
    const kb::Segment& g = f.segment;
    out["segments"].push_back({{"id", f.id},
                               {"centroid", array3(f.camera_centroid)},
                               {"extents", array3(g.extents)},
                               {"points", g.points},
                               {"box",
                                {{"centre", array3(g.centroid)},
                                 {"orientation", quaternion(g.orientation)},
                                 {"extents", array3(g.extents)}}},
                               {"hsv", array3(g.hsv)}});
  }
  out["recognitions"] = Json::array();
  for (const Recognized& x : recognitions) {
    const sp::Detection& d = x.detection;
    const kb::Recognition& g = x.recognition;
    Json item = {{"model", d.model},
                 {"source", g.source},
                 {"type", g.type},
                 {"color", g.color},
                 {"size", g.size},
                 {"similarity", d.similarity},
                 {"image_box", {d.x, d.y, d.width, d.height}},
                 {"centre", array3(d.camera_from_model.translation())},
                 {"pose",
                  {{"position", array3(g.position)},
                   {"orientation", quaternion(g.orientation)},
                   {"extents", array3(g.extents)}}}};
    if (d.hs_agreement) item["hs_agreement"] = *d.hs_agreement;
    out["recognitions"].push_back(std::move(item));
  }
  out["objects"] = kb::objects_json(model);
  out["relations"] = kb::relations_json(model);
  return out;
}

void print_text(std::ostream& out, const sp::FrameResult& result,
                const std::vector<Recognized>& recognitions, const kb::WorldModel& model) {
  if (!result.table) {
    out << "no table plane found\n";
    return;
  }
  const Eigen::Vector4d& p = result.table->plane;
  out << "table: " << p[0] << " x + " << p[1] << " y + " << p[2] << " z + " << p[3]
      << " = 0 (camera frame), " << result.table->inliers.size() << " points\n";
  out << "segments: " << result.segments.size() << "\n";
  for (const sp::FoundSegment& f : result.segments) {
    const Eigen::Vector3d& c = f.camera_centroid;
    const Eigen::Vector3d& e = f.segment.extents;
    out << "  " << f.id << ": centroid (" << c.x() << ", " << c.y() << ", " << c.z() << ") m, box "
        << e.x() << " x " << e.y() << " x " << e.z() << " m, " << f.segment.points
        << " points, hue " << f.segment.hsv.x() << "\n";
  }
  out << "recognitions: " << recognitions.size() << "\n";
  for (const Recognized& x : recognitions) {
    const Eigen::Vector3d& c = x.detection.camera_from_model.translation();
    out << "  " << x.detection.model << " (" << x.recognition.type << ", " << x.recognition.color
        << "): similarity " << x.detection.similarity << ", centre (" << c.x() << ", " << c.y()
        << ", " << c.z() << ") m";
    if (x.detection.hs_agreement) out << ", hs " << *x.detection.hs_agreement;
    out << "\n";
  }
  const std::vector<kb::ObjectState> objects = model.objects();
  out << "objects: " << objects.size() << "\n";
  const auto word = [](const std::string& w) { return w.empty() ? "?" : engine::quote_symbol(w); };
  for (const kb::ObjectState& o : objects) {
    const Eigen::Vector3d& c = o.position;
    const Eigen::Vector3d& e = o.extents;
    out << "  " << word(o.id) << ": " << word(o.type) << " " << word(o.color) << " " << word(o.size)
        << " at (" << c.x() << ", " << c.y() << ", " << c.z() << ") m, box " << e.x() << " x "
        << e.y() << " x " << e.z() << " m\n";
  }
  const std::vector<kb::Relation> relations = model.relations();
  out << "relations: " << relations.size() << "\n";
  for (const kb::Relation& r : relations) out << "  " << r.to_string() << "\n";
}

// What the annotated image shows: the segments, the detections, each object's id where the
// camera sees it, and the relations.
sp::Annotation annotation(const sp::FrameResult& result,
                          const std::vector<Recognized>& recognitions, const kb::WorldModel& model,
                          const sp::RgbdFrame& frame) {
  sp::Annotation a;
  a.segments = result.segments;
  for (const Recognized& x : recognitions) a.detections.push_back(x.detection);
  if (frame.intrinsics) {
    for (const kb::Observation& o : result.observations) {
      const auto* camera = std::get_if<kb::CameraPose>(&o.what);
      if (camera == nullptr) continue;
      const Eigen::Isometry3d camera_from_world = camera->world_from_camera().inverse();
      for (const kb::ObjectState& object : model.objects())
        if (auto pixel = frame.intrinsics->project(camera_from_world * object.position))
          a.labels.push_back({*pixel, object.id});
    }
  }
  for (const kb::Relation& r : model.relations()) a.notes.push_back(r.to_string());
  return a;
}

class PerceiveCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "perceive"; }
  [[nodiscard]] std::string summary() const override {
    return "perceive one frame: the segments, the recognitions of known objects, and the world "
           "model's objects and relations";
  }

  void declare(CLI::App& app) override {
    CLI::Option* cloud =
        app.add_option("cloud", cloud_, "a point cloud (PCD)")->type_name("FILE.pcd");
    CLI::Option* depth =
        app.add_option("--depth", depth_, "a depth image (16-bit, see --depth-scale)")
            ->type_name("IMAGE");
    CLI::Option* color =
        app.add_option("--color", color_, "its registered colour image")->type_name("IMAGE");
    depth->needs(color);
    color->needs(depth);
    cloud->excludes(depth);
    cloud->excludes(color);
    // The camera of an image pair. A PCD file says nothing of its camera but its size, and
    // a 640x480 cloud gets the Kinect's (pcd.h): these are refused with one rather than
    // silently ignored.
    CLI::Option* depth_scale =
        app.add_option("--depth-scale", depth_scale_, "metres per depth unit")
            ->capture_default_str()
            ->check(kFiniteNumber);
    CLI::Option* fx = app.add_option("--fx", fx_, "focal length in pixels (image pair)")
                          ->capture_default_str()
                          ->check(kFiniteNumber);
    CLI::Option* fy = app.add_option("--fy", fy_, "focal length in pixels (image pair)")
                          ->capture_default_str()
                          ->check(kFiniteNumber);
    CLI::Option* cx = app.add_option("--cx", cx_, "principal point (default: the image's centre)")
                          ->check(kFiniteNumber);
    CLI::Option* cy = app.add_option("--cy", cy_, "principal point")->check(kFiniteNumber);
    cx->needs(cy);
    cy->needs(cx);
    for (CLI::Option* camera : {depth_scale, fx, fy, cx, cy}) cloud->excludes(camera);
    add_rules_option(app, rules_,
                     "the rule files (default: rules/tabletop.yaml, else the installed copy)");
    app.add_option("--clustering", clustering_, "how touching objects are parted")
        ->capture_default_str()
        ->check(CLI::IsMember({"convex", "euclidean"}));
    CLI::Option* json = app.add_flag("--json", json_, "one JSON document");
    app.add_flag("--observations", observations_,
                 "the frame's observations, as JSON lines that `scenekb replay` reads")
        ->excludes(json);
    app.add_option("--annotate", annotate_, "write the colour image with what was found")
        ->type_name("OUT.png")
        ->check(kNotEmpty);
    CLI::Option* models =
        app.add_option("--models", models_,
                       "recognise these objects (a model file: docs/perception.md)")
            ->type_name("FILE.yaml");
    app.add_option("--templates", templates_,
                   "LINE-MOD templates saved before, instead of training from the models")
        ->type_name("FILE.yml.gz")
        ->needs(models);
    app.add_option("--save-templates", save_templates_, "save the templates used")
        ->type_name("FILE.yml.gz")
        ->check(kNotEmpty)
        ->needs(models);
    app.add_option("--threshold", threshold_, "LINE-MOD's least similarity, 0..1")
        ->capture_default_str()
        ->check(kFiniteNumber)
        ->needs(models);
    const std::string plain(sp::LinemodSource::kPlainName), hs(sp::LinemodSource::kHsName);
    app.add_option("--source", source_, hs + " (shape and colour) or " + plain + " (shape)")
        ->capture_default_str()
        ->check(CLI::IsMember({plain, hs}))
        ->needs(models);
  }

  int run(Io& io) override {
    if (cloud_.empty() && depth_.empty()) {
      io.err << "scenekb: error: perceive needs a cloud (FILE.pcd) or --depth and --color\n";
      return 2;
    }
    // The options' own checks, each reported under its flag, before any file is read.
    require_valid(camera().validate(),
                  {{"fx", "--fx"},
                   {"fy", "--fy"},
                   {"depth_scale", "--depth-scale"},
                   {"principal_point", "--cx and --cy"}},
                  io.err);
    require_valid(perception_options(true).validate(), {{"threshold", "--threshold"}}, io.err);
    if (rules_.empty()) {
      if (std::string found = default_rules_path(); !found.empty()) {
        rules_.push_back(found);
      } else {
        io.err << "scenekb: error: no rule file: give --rules (rules/tabletop.yaml is not in the "
                  "working directory, nor installed beside this program)\n";
        return 1;
      }
    }
    // No output may overwrite an input, whatever it is called: those named here first, the
    // files the rules include and the model file's meshes once they are known.
    std::vector<std::pair<std::string, std::string>> inputs = {{"the cloud", cloud_},
                                                               {"--depth", depth_},
                                                               {"--color", color_},
                                                               {"--models", models_},
                                                               {"--templates", templates_}};
    for (const std::string& r : rules_) inputs.emplace_back("--rules", r);
    if (overwrites(inputs, io.err)) return 1;
    for (const auto& [flag, output] :
         {std::pair{"--annotate", annotate_}, std::pair{"--save-templates", save_templates_}}) {
      if (std::string problem = output_problem(output); !problem.empty()) {
        io.err << "scenekb: error: " << output << ": " << flag << " " << problem << "\n";
        return 1;
      }
    }
    if (same_file(annotate_, save_templates_)) {
      io.err << "scenekb: error: " << annotate_
             << ": --annotate and --save-templates name one file\n";
      return 1;
    }
    try {
      // The rule file first: a bad one is an error before the frame is segmented (or models
      // trained), not after.
      kb::WorldModel model(rules_);
      std::vector<std::pair<std::string, std::string>> read;
      for (const std::string& f : model.rule_files()) read.emplace_back("a rule file", f);
      if (overwrites(read, io.err)) return 1;
      const sp::RgbdFrame frame = read_frame();
      std::shared_ptr<const sp::LinemodRecognizer> recognizer;
      if (!models_.empty()) {
        if (int status = check_recognizable(frame, io.err); status != 0) return status;
        const sp::ModelFile models = sp::read_model_file(models_);
        std::vector<std::pair<std::string, std::string>> meshes;
        meshes.reserve(models.meshes.size());
        for (const std::string& f : models.meshes) meshes.emplace_back("a mesh of the models", f);
        if (overwrites(meshes, io.err)) return 1;
        recognizer = templates_.empty()
                         ? std::make_shared<const sp::LinemodRecognizer>(
                               models.models, models.views, *frame.intrinsics)
                         : std::make_shared<const sp::LinemodRecognizer>(
                               sp::LinemodRecognizer::load(templates_, models.models));
        if (!save_templates_.empty()) recognizer->save(save_templates_);
      }
      sp::Perception perception(perception_options(recognizer != nullptr), recognizer);
      // No camera pose: the fitted table is the world frame. The relations of one frame are
      // what a world model makes of its observations.
      const sp::FrameResult result = perception.process(frame, std::nullopt, 0.0);
      model.observe(result.observations);
      const std::vector<Recognized> recognitions = recognized(result, source_);
      if (!annotate_.empty())
        sp::write_annotated(annotate_, frame, annotation(result, recognitions, model, frame));
      if (observations_) {
        for (const kb::Observation& o : result.observations)
          io.out << kb::write_observation(o) << "\n";
      } else if (json_) {
        // A file name need not be UTF-8; JSON must be: bytes that are not become U+FFFD.
        io.out << to_json(result, recognitions, model, input_name())
                      .dump(-1, ' ', false, Json::error_handler_t::replace)
               << "\n";
      } else {
        print_text(io.out, result, recognitions, model);
      }
    } catch (const rules::InputError& e) {  // a file that cannot be read or used: located
      io.err << e.what();
      return 1;
    } catch (const std::bad_alloc&) {
      // The inputs are checked against their own headers, but a model file may still ask for
      // more than the machine has.
      io.err << "scenekb: error: out of memory perceiving " << input_name()
             << (models_.empty() ? std::string() : " with the models of " + models_) << "\n";
      return 1;
    } catch (const std::invalid_argument& e) {
      // A model file whose models give no templates (too small to see from the views), say.
      io.err << "scenekb: error: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }

 private:
  [[nodiscard]] std::string input_name() const { return cloud_.empty() ? depth_ : cloud_; }

  // True, having said so on `err`, if an output (--annotate, --save-templates) is one of
  // `inputs` (what each is, and its path).
  [[nodiscard]] bool overwrites(const std::vector<std::pair<std::string, std::string>>& inputs,
                                std::ostream& err) const {
    for (const auto& [flag, output] :
         {std::pair{"--annotate", annotate_}, std::pair{"--save-templates", save_templates_}}) {
      for (const auto& [what, input] : inputs) {
        if (!same_file(output, input)) continue;
        err << "scenekb: error: " << output << ": " << flag << " would overwrite an input (" << what
            << ")\n";
        return true;
      }
    }
    return false;
  }

  // The camera of an image pair.
  [[nodiscard]] sp::PinholeCamera camera() const {
    sp::PinholeCamera camera;
    camera.fx = fx_;
    camera.fy = fy_;
    if (cx_ && cy_) camera.principal_point = Eigen::Vector2d(*cx_, *cy_);
    camera.depth_scale = depth_scale_;
    return camera;
  }

  // Segmentation, and the LINE-MOD source asked for when there are models; with LINE-MOD&HS,
  // the segment classifier after it, as `scenekb run` has them.
  [[nodiscard]] sp::PerceptionOptions perception_options(bool recognizing) const {
    sp::PerceptionOptions options;
    options.segmenter.clustering =
        clustering_ == "euclidean" ? sp::Clustering::kEuclidean : sp::Clustering::kConvex;
    options.threshold = threshold_;
    options.linemod.enabled = recognizing && source_ == sp::LinemodSource::kPlainName;
    options.linemod_hs.enabled = recognizing && source_ == sp::LinemodSource::kHsName;
    options.segment_classifier.enabled = options.linemod_hs.enabled;
    return options;
  }

  [[nodiscard]] sp::RgbdFrame read_frame() const {
    if (!cloud_.empty()) return sp::read_pcd(cloud_).frame;
    return sp::read_rgbd_images(depth_, color_, camera());
  }

  // 0, or 1 with the reason why LINE-MOD cannot search the frame.
  int check_recognizable(const sp::RgbdFrame& frame, std::ostream& err) const {
    if (!frame.organized()) {
      err << "scenekb: error: " << input_name()
          << ": recognition needs an organized frame (an image), this cloud is not one\n";
      return 1;
    }
    if (!frame.intrinsics) {
      err << "scenekb: error: " << input_name() << ": recognition needs the camera, and a "
          << frame.width << "x" << frame.height
          << " cloud has none known (only 640x480 and its halves and quarters get the "
             "Kinect's; give the frame as an image pair with --fx, --fy)\n";
      return 1;
    }
    return 0;
  }

  std::string cloud_;
  std::string depth_, color_;
  double depth_scale_ = 0.001;
  double fx_ = 525.0, fy_ = 525.0;
  std::optional<double> cx_, cy_;
  std::vector<std::string> rules_;
  std::string clustering_ = "convex";
  bool json_ = false;
  bool observations_ = false;
  std::string annotate_;
  std::string models_;
  std::string templates_;
  std::string save_templates_;
  double threshold_ = 0.95;
  std::string source_ = std::string(sp::LinemodSource::kHsName);
};

}  // namespace

std::unique_ptr<Command> perceive_command() { return std::make_unique<PerceiveCommand>(); }

std::string default_rules_path() {
  std::vector<std::filesystem::path> candidates{"rules/tabletop.yaml"};
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(self.parent_path() / SCENEKB_RULES_FROM_BINDIR / "tabletop.yaml");
  for (const std::filesystem::path& p : candidates)
    if (std::filesystem::is_regular_file(p, ec)) return p.lexically_normal().string();
  return {};
}

}  // namespace scenekb::cli
