#include "perceive.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>

#include "scenekb/kb/world_model.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/frame_relations.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/pcd.h"
#include "scenekb/perception/segmentation.h"

namespace scenekb::cli {

namespace {

namespace sp = scenekb::perception;

nlohmann::json array3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json to_json(const sp::Segmentation& s, const std::vector<sp::SegmentRelation>& r,
                       const std::string& input) {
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
  // Recognition (LINE-MOD) is not part of perceive yet.
  out["recognitions"] = nlohmann::json::array();
  out["relations"] = nlohmann::json::array();
  for (const sp::SegmentRelation& relation : r) {
    nlohmann::json item = {relation.name};
    for (int id : relation.segments) item.push_back(id);
    out["relations"].push_back(item);
  }
  return out;
}

void print_text(std::ostream& out, const sp::Segmentation& s,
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
  out << "recognitions: 0 (recognition is not part of perceive yet)\n";
  out << "relations: " << relations.size() << "\n";
  for (const sp::SegmentRelation& r : relations) {
    out << "  " << r.name << "(";
    for (std::size_t k = 0; k < r.segments.size(); ++k) out << (k > 0 ? ", " : "") << r.segments[k];
    out << ")\n";
  }
}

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
    sp::SegmenterOptions options;
    options.clustering =
        o.clustering == "euclidean" ? sp::Clustering::euclidean : sp::Clustering::convex;
    const sp::Segmentation segmentation = sp::segment_tabletop(frame, options);
    kb::WorldModel model(rules);
    const std::vector<sp::SegmentRelation> relations = sp::relate_segments(segmentation, model);
    if (!o.annotate.empty()) sp::write_annotated(o.annotate, frame, segmentation, relations);
    if (o.json) {
      out << to_json(segmentation, relations, o.cloud.empty() ? o.depth : o.cloud).dump() << "\n";
    } else {
      print_text(out, segmentation, relations);
    }
  } catch (const sp::PerceptionError& e) {
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  } catch (const kb::RuleFileError& e) {
    err << e.what();
    return 1;
  }
  return 0;
}

}  // namespace scenekb::cli
