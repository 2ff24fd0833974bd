#include "perceive.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <system_error>

#include "scenekb/kb/world_model.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/frame_relations.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/model_file.h"
#include "scenekb/perception/pcd.h"
#include "scenekb/perception/perception.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::cli {

namespace {

namespace sp = scenekb::perception;

nlohmann::json array3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// What a recognition is, where in the image and where in the camera's and the table's frames.
struct Recognized {
  sp::Detection detection;
  kb::Recognition recognition;  // in the table frame
};

nlohmann::json quaternion(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

nlohmann::json to_json(const sp::Segmentation& s, const std::vector<Recognized>& recognized,
                       const std::vector<sp::SegmentRelation>& r, const std::string& input) {
  nlohmann::json out;
  out["input"] = input;
  if (s.table) {
    const sp::Table& t = *s.table;
    const Eigen::Quaterniond& q = t.camera_pose.orientation;
    out["table"] = {{"plane", {t.plane[0], t.plane[1], t.plane[2], t.plane[3]}},
                    {"inliers", t.inliers.size()},
                    {"camera_in_table",
                     {{"position", array3(t.camera_pose.position)},
                      {"orientation", {q.w(), q.x(), q.y(), q.z()}}}}};
  } else {
    out["table"] = nullptr;
  }
  out["segments"] = nlohmann::json::array();
  for (const sp::FoundSegment& f : s.segments) {
    const kb::Segment& g = f.segment;
    const Eigen::Quaterniond& q = g.orientation;
    out["segments"].push_back({{"id", f.id},
                               {"centroid", array3(f.camera_centroid)},
                               {"extents", array3(g.extents)},
                               {"points", g.points},
                               {"box",
                                {{"centre", array3(g.centroid)},
                                 {"orientation", {q.w(), q.x(), q.y(), q.z()}},
                                 {"extents", array3(g.extents)}}},
                               {"hsv", array3(g.hsv)}});
  }
  out["recognitions"] = nlohmann::json::array();
  for (const Recognized& x : recognized) {
    const sp::Detection& d = x.detection;
    const kb::Recognition& g = x.recognition;
    nlohmann::json item = {{"model", d.model},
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
    out["recognitions"].push_back(item);
  }
  out["relations"] = nlohmann::json::array();
  for (const sp::SegmentRelation& relation : r) {
    nlohmann::json item = {relation.name};
    for (int id : relation.segments) item.push_back(id);
    out["relations"].push_back(item);
  }
  return out;
}

void print_text(std::ostream& out, const sp::Segmentation& s,
                const std::vector<Recognized>& recognized,
                const std::vector<sp::SegmentRelation>& relations) {
  if (!s.table) {
    out << "no table plane found\n";
    return;
  }
  const Eigen::Vector4d& p = s.table->plane;
  out << "table: " << p[0] << " x + " << p[1] << " y + " << p[2] << " z + " << p[3]
      << " = 0 (camera frame), " << s.table->inliers.size() << " points\n";
  out << "segments: " << s.segments.size() << "\n";
  for (const sp::FoundSegment& f : s.segments) {
    const Eigen::Vector3d& c = f.camera_centroid;
    const Eigen::Vector3d& e = f.segment.extents;
    out << "  " << f.id << ": centroid (" << c.x() << ", " << c.y() << ", " << c.z() << ") m, box "
        << e.x() << " x " << e.y() << " x " << e.z() << " m, " << f.segment.points
        << " points, hue " << f.segment.hsv.x() << "\n";
  }
  out << "recognitions: " << recognized.size() << "\n";
  for (const Recognized& x : recognized) {
    const Eigen::Vector3d& c = x.detection.camera_from_model.translation();
    out << "  " << x.detection.model << " (" << x.recognition.type << ", " << x.recognition.color
        << "): similarity " << x.detection.similarity << ", centre (" << c.x() << ", " << c.y()
        << ", " << c.z() << ") m";
    if (x.detection.hs_agreement) out << ", hs " << *x.detection.hs_agreement;
    out << "\n";
  }
  out << "relations: " << relations.size() << "\n";
  for (const sp::SegmentRelation& r : relations) {
    out << "  " << r.name << "(";
    for (std::size_t k = 0; k < r.segments.size(); ++k) out << (k > 0 ? ", " : "") << r.segments[k];
    out << ")\n";
  }
}

std::string input_name(const PerceiveOptions& o) { return o.cloud.empty() ? o.depth : o.cloud; }

}  // namespace

std::string default_rules_path() {
  for (const std::filesystem::path& p :
       {std::filesystem::path("rules/tabletop.yaml"),
        std::filesystem::path(SCENEKB_INSTALLED_RULES_DIR) / "tabletop.yaml"}) {
    if (std::filesystem::is_regular_file(p)) return p.string();
  }
  return {};
}

int perceive(const PerceiveOptions& o, std::ostream& out, std::ostream& err) {
  const std::string rules = o.rules.empty() ? default_rules_path() : o.rules;
  if (rules.empty()) {
    err << "scenekb: error: no rule file: give --rules (rules/tabletop.yaml is not in the "
           "working directory, nor installed in "
        << SCENEKB_INSTALLED_RULES_DIR << ")\n";
    return 1;
  }
  try {
    // The rule file first: a bad one is an error before the frame is segmented (or models
    // trained), not after.
    kb::WorldModel model(rules);
    // The annotated image must not overwrite an input.
    for (const std::string& input : {o.cloud, o.depth, o.color}) {
      std::error_code ec;
      if (!o.annotate.empty() && !input.empty() &&
          std::filesystem::equivalent(o.annotate, input, ec)) {
        err << "scenekb: error: " << o.annotate << ": --annotate would overwrite an input\n";
        return 1;
      }
    }
    sp::RgbdFrame frame;
    if (!o.cloud.empty()) {
      frame = sp::read_pcd(o.cloud).frame;
    } else {
      sp::PinholeCamera camera;
      camera.fx = o.fx;
      camera.fy = o.fy;
      if (o.cx && o.cy) camera.principal_point = Eigen::Vector2d(*o.cx, *o.cy);
      camera.depth_scale = o.depth_scale;
      frame = sp::read_rgbd_images(o.depth, o.color, camera);
    }
    std::shared_ptr<const sp::LinemodRecognizer> recognizer;
    if (!o.models.empty()) {
      if (!frame.organized()) {
        err << "scenekb: error: " << input_name(o)
            << ": recognition needs an organized frame (an image), this cloud is not one\n";
        return 1;
      }
      if (!frame.intrinsics) {
        err << "scenekb: error: " << input_name(o) << ": recognition needs the camera, and a "
            << frame.width << "x" << frame.height
            << " cloud has none known (only 640x480 and its halves and quarters get the "
               "Kinect's; give the frame as an image pair with --fx, --fy)\n";
        return 1;
      }
      const sp::ModelFile models = sp::read_model_file(o.models);
      recognizer = o.templates.empty()
                       ? std::make_shared<const sp::LinemodRecognizer>(models.models, models.views,
                                                                       *frame.intrinsics)
                       : std::make_shared<const sp::LinemodRecognizer>(
                             sp::LinemodRecognizer::load(o.templates, models.models));
      if (!o.save_templates.empty()) recognizer->save(o.save_templates);
    }
    sp::PerceptionOptions options;
    options.segmenter.clustering =
        o.clustering == "euclidean" ? sp::Clustering::euclidean : sp::Clustering::convex;
    options.threshold = o.threshold;
    options.linemod.enabled = recognizer && o.source == "linemod";
    options.linemod_hs.enabled = recognizer && o.source == "linemod_hs";
    sp::Perception perception(options, recognizer);
    // No camera pose: the fitted table is the world frame.
    sp::FrameResult result = perception.process(frame, std::nullopt, 0.0);
    const sp::Segmentation segmentation{result.table, std::move(result.segments)};
    std::vector<Recognized> recognized;
    if (result.table)
      for (const sp::Detection& d : o.source == "linemod" ? result.linemod : result.linemod_hs)
        recognized.push_back(
            {d, recognizer->to_recognition(d, result.table->camera_pose, o.source)});
    const std::vector<sp::SegmentRelation> relations = sp::relate_segments(segmentation, model);
    std::vector<sp::Detection> drawn;
    drawn.reserve(recognized.size());
    for (const Recognized& x : recognized) drawn.push_back(x.detection);
    if (!o.annotate.empty()) sp::write_annotated(o.annotate, frame, segmentation, relations, drawn);
    if (o.json) {
      // A file name need not be UTF-8; JSON must be: bytes that are not become U+FFFD.
      out << to_json(segmentation, recognized, relations, input_name(o))
                 .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
          << "\n";
    } else {
      print_text(out, segmentation, recognized, relations);
    }
  } catch (const sp::PerceptionError& e) {
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    // The inputs are checked against their own headers, but a model file may still ask for
    // more than the machine has.
    err << "scenekb: error: out of memory perceiving " << input_name(o)
        << (o.models.empty() ? std::string() : " with the models of " + o.models) << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    // A model file whose models give no templates (too small to see from the views), say.
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  } catch (const kb::RuleFileError& e) {
    err << e.what();
    return 1;
  }
  return 0;
}

}  // namespace scenekb::cli
