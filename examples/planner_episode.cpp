// What a task planner sees of the world model: it builds a two-block tower, takes the top
// away and puts it back beside the base, feeding the observations a camera would give, and
// after each phase reads the relations, asks why one holds, and what happened to a block.
//
//   build/release/examples/planner_episode [RULES]   (default: rules/tabletop.yaml)
#include <iostream>
#include <string>
#include <vector>

#include "scenekb/kb/world_model.h"

namespace {

using scenekb::kb::CameraPose;
using scenekb::kb::Observation;
using scenekb::kb::Recognition;
using scenekb::kb::Tick;
using scenekb::kb::WorldModel;

// A small cube of `color` at (x, y) on `level` (0: on the table), as LINE-MOD&HS reports it.
Recognition cube(const std::string& color, double x, double y, int level) {
  Recognition r;
  r.source = "linemod_hs";
  r.type = "cube";
  r.color = color;
  r.size = "small";
  r.position = {x, y, 0.025 + 0.05 * level};
  r.extents = {0.05, 0.05, 0.05};
  r.similarity = 0.97;
  return r;
}

// The camera 0.6 m in front of the table and 0.5 m up, looking at the origin.
CameraPose camera() {
  CameraPose c;
  c.position = {0, -0.6, 0.5};
  const Eigen::Vector3d z = (Eigen::Vector3d::Zero() - c.position).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d r;
  r << x, z.cross(x), z;
  c.orientation = Eigen::Quaterniond(r);
  return c;
}

class Episode {
 public:
  explicit Episode(WorldModel& model) : model_(model) {}
  // Frames of 0.5 s: the camera, what is recognised, a tick.
  void frames(int n, const std::vector<Recognition>& seen) {
    for (int i = 0; i < n; ++i) {
      t_ += 0.5;
      model_.observe(Observation{t_, camera()});
      for (const Recognition& r : seen) model_.observe(Observation{t_, r});
      model_.observe(Observation{t_, Tick{}});
    }
  }

 private:
  WorldModel& model_;
  double t_ = 0;
};

void print_relations(const WorldModel& model, const std::string& phase) {
  std::cout << "--- " << phase << "\n  relations:";
  for (const scenekb::kb::Relation& r : model.relations()) std::cout << " " << r.to_string();
  std::cout << "\n";
  for (const scenekb::kb::ObjectState& o : model.objects()) {
    std::cout << "  " << o.id << ": " << o.color << " " << o.type << ", confidence " << o.confidence
              << (o.in_scene ? ", in the scene" : ", remembered") << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string rules = argc > 1 ? argv[1] : SCENEKB_TABLETOP_RULES;
  WorldModel model(rules);
  std::size_t changes = 0;
  model.subscribe([&](const scenekb::engine::ChangeSet& cs) { changes += cs.size(); });
  Episode episode(model);

  // A red cube, then a blue one on it: from then on the red one is covered, never recognised.
  episode.frames(2, {cube("red", 0, 0, 0)});
  episode.frames(4, {cube("blue", 0.004, 0, 1)});
  print_relations(model, "a tower of two");
  std::cout << "  why on(obj2, obj1)?\n" << model.explain("on(obj2, obj1)");

  // The blue one is taken away: unseen, it loses confidence and leaves the scene; the red one
  // is no longer covered, and expected again.
  episode.frames(8, {});
  episode.frames(2, {cube("red", 0, 0, 0)});
  print_relations(model, "the top taken away");

  // Put back beside the red one: it is the remembered blue cube, not a new one.
  episode.frames(2, {cube("red", 0, 0, 0), cube("blue", 0.1, 0.05, 0)});
  print_relations(model, "the blue cube put back beside");
  std::cout << "  why is obj2 in the scene?\n" << model.explain("in_scene(obj2)");
  std::cout << "  what happened to obj2 (" << model.history("obj2").size() << " updates):\n";
  for (const scenekb::engine::UpdateRecord& r : model.history("obj2")) {
    std::cout << "    " << r.heading() << "\n";
  }
  std::cout << changes << " changes in all\n";
  return 0;
}
