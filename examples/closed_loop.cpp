// A closed loop with a real planner: the synthetic world (rendered, perceived by segmentation
// and LINE-MOD&HS) -> the world model -> clingo plans a tower from the KB's ASP export ->
// each action is executed in the world (the block moves, and is rendered there) and told to
// the KB -> a watch guards the next step's preconditions and what the plan has built so far
// -> when an outside intervention (scripted: the green block knocked off the blue one)
// breaks it, the loop says which condition went, why, and replans from the KB.
//
//   build/release/examples/closed_loop [SCENARIO]   (default: examples/scenarios/closed_loop.yaml)
//
// The robot acts on what the KB believes: to pick obj2 it reaches where the KB has obj2 (the
// world block nearest that pose), as a real arm would.
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include <unistd.h>

#include "planning/clingo_plan.h"
#include "scenekb/kb/state.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/episode.h"
#include "scenekb/perception/scenario_state.h"

namespace {

namespace engine = scenekb::engine;
namespace kb = scenekb::kb;
namespace perception = scenekb::perception;
namespace planning = scenekb::planning;

// The world the robot acts in: a scenario whose steps the loop appends as it acts, rendered
// and perceived frame by frame as perception::Episode does.
class LiveWorld {
 public:
  explicit LiveWorld(perception::Scenario scenario)
      : scenario_(std::move(scenario)),
        recognizer_(std::make_shared<const perception::LinemodRecognizer>(
            scenario_.models.models, scenario_.models.views, perception::Intrinsics{})),
        camera_(perception::Intrinsics{}, scenario_.render),
        perception_(perception::PerceptionOptions{}, recognizer_) {
    for (const perception::ScenarioStep& s : scenario_.steps) {
      if (const auto* p = std::get_if<perception::Place>(&s.what))
        objects_[p->object.name] = p->object;
    }
  }

  [[nodiscard]] double now() const { return t_; }
  // Runs `seconds` of frames into the model.
  void run(kb::WorldModel& model, double seconds) {
    const double end = t_ + seconds;
    while (t_ + 1e-9 < end) {
      t_ = perception::frame_time(scenario_, k_);
      const perception::ScenarioState state = perception::state_at(scenario_, t_);
      camera_.set_options(perception::frame_render_options(scenario_, state, k_));
      camera_.render(state.scene, state.head.camera_pose(camera_.intrinsics()), frame_);
      const perception::FrameResult r = perception_.process(frame_.frame, frame_.camera, t_);
      model.observe(r.observations);
      ++k_;
    }
  }
  // The world block nearest to `where` (what the gripper closes on), or empty.
  [[nodiscard]] std::string block_at(const Eigen::Vector3d& where) const {
    const perception::ScenarioState state = perception::state_at(scenario_, t_);
    std::string best;
    double best_d = 0.06;  // the gripper misses what is farther than this
    for (const perception::PlacedObject& o : state.truth) {
      const double d = (o.position - where).norm();
      if (d < best_d) {
        best = o.name;
        best_d = d;
      }
    }
    return best;
  }
  [[nodiscard]] Eigen::Vector3d position(const std::string& name) const {
    for (const perception::PlacedObject& o : perception::state_at(scenario_, t_).truth) {
      if (o.name == name) return o.position;
    }
    throw std::logic_error("no block " + name + " on the table");
  }
  void remove(const std::string& name) { add(perception::Remove{name}); }
  void place(const std::string& name, const Eigen::Vector3d& at) {
    add(perception::Place{objects_.at(name), at, 0});
  }
  void move(const std::string& name, const Eigen::Vector3d& at) {
    add(perception::Move{name, at, std::nullopt});
  }

 private:
  void add(std::variant<perception::Place, perception::Remove, perception::Move,
                        perception::TurnHead, perception::Light>
               what) {
    // At the next frame's time, so the frame shows it.
    scenario_.steps.push_back({perception::frame_time(scenario_, k_), std::move(what), {}});
  }
  perception::Scenario scenario_;
  std::shared_ptr<const perception::LinemodRecognizer> recognizer_;
  perception::SyntheticCamera camera_;
  perception::Perception perception_;
  perception::RenderedFrame frame_;
  std::map<std::string, perception::ScenarioObject> objects_;
  double t_ = 0;
  std::size_t k_ = 0;
};

std::string describe(const planning::Step& s) { return kb::to_string(kb::Action{0, s.what}); }

// What must hold for a step to be taken (the rule file's conditions for its update, as a
// watched query), and what the plan has built so far must still hold.
std::string preconditions(const planning::Step& s, const std::vector<std::string>& built) {
  std::vector<std::string> parts = built;
  if (const auto* p = std::get_if<kb::Pick>(&s.what)) {
    parts.push_back("clear(" + p->object + ")");
    parts.push_back("handempty");
  } else if (const auto* p = std::get_if<kb::PlaceOn>(&s.what)) {
    parts.push_back("holding(" + p->object + ")");
    parts.push_back("clear(" + p->base + ")");
  } else {
    parts.push_back("holding(" + std::get<kb::PlaceOnTable>(s.what).object + ")");
  }
  std::string text;
  for (const std::string& p : parts) text += (text.empty() ? "" : ", ") + p;
  return text;
}

std::vector<std::string> split_conditions(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  int depth = 0;
  for (char c : text) {
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(item);
      item.clear();
      continue;
    }
    if (!(item.empty() && c == ' ')) item += c;
  }
  if (!item.empty()) out.push_back(item);
  return out;
}

bool tower_built(const kb::WorldModel& model, const std::vector<std::string>& top_first) {
  std::map<std::string, std::string> color;
  for (const kb::ObjectState& o : model.objects()) {
    if (o.in_scene) color[o.id] = o.color;
  }
  std::set<std::pair<std::string, std::string>> on_colors;
  std::set<std::string> table_colors;
  for (const kb::Relation& r : model.relations()) {
    if (r.name == "on" && r.args.size() == 2) {
      on_colors.insert({color[r.args[0].symbol_name()], color[r.args[1].symbol_name()]});
    }
    if (r.name == "onTable") table_colors.insert(color[r.args[0].symbol_name()]);
  }
  for (std::size_t i = 0; i + 1 < top_first.size(); ++i) {
    if (!on_colors.contains({top_first[i], top_first[i + 1]})) return false;
  }
  return table_colors.contains(top_first.back());
}

// The world's tower, from the blocks' true positions: each on the next, the last on the table.
bool world_tower_built(const LiveWorld& world, const std::vector<std::string>& top_first) {
  for (std::size_t i = 0; i + 1 < top_first.size(); ++i) {
    const Eigen::Vector3d up = world.position(top_first[i]);
    const Eigen::Vector3d down = world.position(top_first[i + 1]);
    if ((up - down - Eigen::Vector3d(0, 0, 0.05)).norm() > 0.01) return false;
  }
  return std::abs(world.position(top_first.back()).z() - 0.025) < 0.005;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scenario_path =
      argc > 1 ? argv[1] : std::string(SCENEKB_SOURCE_DIR) + "/examples/scenarios/closed_loop.yaml";
  const std::string encoding =
      std::string(SCENEKB_SOURCE_DIR) + "/examples/planning/blocksworld.lp";
  const std::vector<std::string> target = {"red", "green", "blue"};  // top first
  const std::string scratch = (std::filesystem::temp_directory_path() /
                               ("scenekb_closed_loop_" + std::to_string(::getpid()) + ".lp"))
                                  .string();
  try {
    LiveWorld world(perception::read_scenario(scenario_path));
    kb::WorldModel model(std::string(SCENEKB_SOURCE_DIR) + "/rules/tabletop.yaml");
    world.run(model, 1.0);
    std::cout << "t=" << world.now() << " the KB sees:";
    for (const kb::Relation& r : model.relations()) std::cout << " " << r.to_string();
    std::cout << "\n";

    int replans = 0;
    bool intervened = false;
    std::string held;  // the world block in the gripper
    bool green_on_blue = false;
    std::vector<std::pair<double, double>> free_spots = {{0.1, -0.15}, {0.1, 0.15}, {-0.1, 0.15}};
    for (int attempt = 0; attempt < 4 && !tower_built(model, target); ++attempt) {
      if (attempt > 0) ++replans;
      const planning::Plan plan = planning::plan_with_clingo(encoding, kb::to_asp(model.state()),
                                                             planning::tower_goal(target), scratch);
      if (!plan.found) {
        std::cout << "clingo found no plan:\n" << plan.output;
        return 1;
      }
      std::cout << (attempt == 0 ? "plan" : "replan") << " (clingo, " << plan.steps.size()
                << " steps):";
      for (const planning::Step& s : plan.steps) std::cout << " " << describe(s);
      std::cout << "\n";
      std::vector<std::string> built;
      bool broken = false;
      green_on_blue = false;
      for (std::size_t i = 0; i < plan.steps.size() && !broken; ++i) {
        const planning::Step& step = plan.steps[i];
        // Until the step is taken, a watch guards its preconditions and what the plan has
        // built; the world goes on meanwhile (perception settles, someone may intervene).
        const std::string guard = preconditions(step, built);
        std::string why;
        const std::uint64_t watch = model.watch(guard, [&](const kb::WatchUpdate& u) {
          if (u.answers > 0 || broken) return;
          broken = true;
          why = "the watch fired at t=" + engine::Constant(world.now()).to_text() + ":";
          for (const std::string& c : split_conditions(guard)) {
            if (model.explain(c).find("does not hold") != std::string::npos) why += " " + c;
          }
          why += " no longer holds; what changed:";
          for (const engine::Change ch : *u.cause) {
            const std::string atom = model.engine().format(ch.atom);
            if (atom.starts_with("watch_") || atom.starts_with("now(")) continue;
            if (atom.starts_with("pose(") || atom.starts_with("expected_since(")) continue;
            why += std::string(" ") + (ch.in ? "+" : "-") + atom;
          }
        });
        if (model.answers(watch).empty()) {
          broken = true;
          why = "its preconditions do not hold: " + guard;
        }
        // The intervention: once green stands on blue, someone knocks it off.
        if (!broken && !intervened && green_on_blue) {
          intervened = true;
          world.move("green", {-0.12, -0.12, 0.025});
          std::cout << "  t=" << world.now()
                    << " intervention: green knocked off blue, onto the table\n";
          for (int k = 0; k < 30 && !broken; ++k) world.run(model, 0.1);
        }
        if (!broken) world.run(model, 0.3);
        model.unwatch(watch);
        if (broken) {
          std::cout << "  step " << i + 1 << " " << describe(step) << " not taken: " << why
                    << "\n  the KB then:";
          for (const kb::Relation& r : model.relations()) std::cout << " " << r.to_string();
          std::cout << "\n";
          // Why each lost condition does not hold now, in the KB's words (the first lines).
          for (const std::string& c : split_conditions(guard)) {
            if (model.explain(c).find("does not hold") == std::string::npos) continue;
            std::istringstream lines(model.why_not(c));
            std::string line;
            std::cout << "  why not " << c << ":\n";
            for (int n = 0; n < 6 && std::getline(lines, line); ++n)
              std::cout << "    " << line << "\n";
          }
          break;
        }
        // Execute it: the arm acts where the KB believes the objects are.
        kb::Action action{world.now() + 0.05, step.what};
        if (const auto* p = std::get_if<kb::Pick>(&step.what)) {
          held = world.block_at(model.object(p->object)->position);
          if (held.empty()) throw std::runtime_error("the gripper closed on nothing");
          world.remove(held);
        } else if (const auto* p = std::get_if<kb::PlaceOn>(&step.what)) {
          const std::string base = world.block_at(model.object(p->base)->position);
          if (base.empty()) throw std::runtime_error("nothing to put it on");
          world.place(held, world.position(base) + Eigen::Vector3d(0.002, 0, 0.05));
          green_on_blue = held == "green" && base == "blue";
          built.push_back("on(" + p->object + ", " + p->base + ")");
          held.clear();
        } else {
          auto& table = std::get<kb::PlaceOnTable>(action.what);
          table.x = free_spots.back().first;
          table.y = free_spots.back().second;
          free_spots.pop_back();
          world.place(held, {table.x, table.y, 0.025});
          held.clear();
        }
        model.act(action);
        std::cout << "  step " << i + 1 << " t=" << action.t << " " << kb::to_string(action)
                  << " (it needed: " << guard << ")\n";
        world.run(model, 0.6);
      }
      if (!broken) world.run(model, 0.5);
    }
    std::filesystem::remove(scratch);
    const bool built_kb = tower_built(model, target);
    const bool built_world = world_tower_built(world, target);
    std::cout << "t=" << world.now() << " the KB sees:";
    for (const kb::Relation& r : model.relations()) std::cout << " " << r.to_string();
    std::cout << "\nstructure built: " << (built_kb ? "yes" : "no") << " in the KB, "
              << (built_world ? "yes" : "no") << " in the world; replans: " << replans
              << "; intervention: " << (intervened ? "yes" : "no") << "\n";
    return built_kb && built_world ? 0 : 1;
  } catch (const std::exception& e) {
    std::filesystem::remove(scratch);
    std::cerr << "closed_loop: " << e.what() << "\n";
    return 1;
  }
}
