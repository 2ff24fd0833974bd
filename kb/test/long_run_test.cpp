// A robot runs for days: the world model's memory must follow the scene, not its history.
// Hours of a bounded scene at one frame a second: three cubes that stay, a fourth picked up
// and put back every minute (its segment makes an unknown object first, which gives way to
// it), and a transient segment every six seconds (a hand), which becomes an unknown object and
// is forgotten. Sampled at the same phase of every cycle, as many facts and justifications
// are held after two hours as after ten minutes, and the histories stay at their bound (a
// small one, so that it is reached); the same after ten hours as after seven with the
// default bounds; and the heap grows by no more than the names of the objects made between.
#include <gtest/gtest.h>

#include <malloc.h>

#include <cmath>
#include <cstdio>

#include "scenekb/kb/world_model.h"
#include "tabletop_test_support.h"

namespace scenekb::kb {
namespace {

using test::looking_at;

class BoundedScene {
 public:
  explicit BoundedScene(WorldModel& model) : model_(model) {
    camera_.position = {0, -0.6, 0.5};
    camera_.orientation = looking_at(camera_.position, {0, 0, 0});
  }

  // The frame at second `s`.
  void frame(int s) {
    const double t = s;
    model_.observe(Observation{t, camera_});
    const double xs[] = {-0.2, -0.07, 0.06, 0.19};
    const char* colors[] = {"red", "green", "blue", "yellow"};
    // The fourth cube is away for the first 20 seconds of every minute, and comes back
    // within 2 cm of its place.
    const bool fourth_away = s % 60 < 20;
    const double back_at = 0.19 + 0.01 * std::sin(s / 60);
    for (int b = 0; b < 4; ++b) {
      if (b == 3 && fourth_away) continue;
      const Eigen::Vector3d at(b == 3 ? back_at : xs[b], 0.05, 0.025);
      segment(t, at, 500);  // segments first: the runner's order puts them after, this is worse
      Recognition r;
      r.source = "test";
      r.type = "cube";
      r.color = colors[b];
      r.size = "small";
      r.position = at;
      r.extents = {0.05, 0.05, 0.05};
      r.similarity = 0.97;
      model_.observe(Observation{t, r});
    }
    // A hand: a segment for one frame, somewhere in front of the cubes.
    if (s % 6 == 0) segment(t, {0.1 * std::sin(s), -0.1, 0.04}, 900);
    model_.observe(Observation{t, Tick{}});
  }

 private:
  void segment(double t, const Eigen::Vector3d& at, long points) {
    Segment g;
    g.source = "test";
    g.centroid = at;
    g.extents = {0.05, 0.05, 0.05};
    g.points = points;
    g.hsv = {0, 0.5, 0.5};
    model_.observe(Observation{t, g});
  }

  WorldModel& model_;
  CameraPose camera_;
};

std::size_t heap_in_use() { return mallinfo2().uordblks; }

// Runs the scene from second 0 to `end`, and checks that what the model holds at `end` is
// what it held at `warm_up` (both at the same phase of the minute), the names made between
// aside.
void holds_what_it_held(const engine::EngineOptions& options, int warm_up, int end) {
  WorldModel model(SCENEKB_TABLETOP_RULES, options);
  BoundedScene scene(model);
  engine::Engine::Holdings early;
  std::size_t early_heap = 0;
  for (int s = 0; s <= end; ++s) {
    scene.frame(s);
    if (s == warm_up) {
      early = model.engine().holdings();
      early_heap = heap_in_use();
    }
  }
  const engine::Engine::Holdings late = model.engine().holdings();
  // The scene: four cubes known, none lost to a new id on its way back.
  std::size_t cubes = 0;
  for (const ObjectState& o : model.objects()) cubes += o.type == "cube" ? 1 : 0;
  EXPECT_EQ(cubes, 4U);
  EXPECT_EQ(late.facts, early.facts);
  EXPECT_EQ(late.justifications, early.justifications);
  // OUT facts are reclaimed in sweeps, once there are more than garbage_slack of them.
  EXPECT_LE(late.stored_facts, late.facts + options.garbage_slack);
  EXPECT_EQ(early.history_symbols, options.history_symbols);
  EXPECT_EQ(late.history_symbols, options.history_symbols);
  EXPECT_LE(late.history_records, options.history_symbols * options.history_length);
  // What does grow: every id made is a name kept (the symbol table), one an object: the
  // hand every six seconds and the fourth cube's unknown object every minute.
  const std::size_t names = late.symbols - early.symbols;
  const double minutes = (end - warm_up) / 60.0;
  EXPECT_GT(static_cast<double>(names), 10 * minutes);
  EXPECT_LT(static_cast<double>(names), 13 * minutes);
  // The heap, where the allocator says (an ASan build's does not): a name costs tens of
  // bytes (about 170 here); a history kept per forgotten object costs kilobytes each.
  const std::size_t late_heap = heap_in_use();
  if (early_heap > 0) {
    const auto growth = static_cast<double>(late_heap) - static_cast<double>(early_heap);
    EXPECT_LT(growth, 400.0 * static_cast<double>(names))
        << early_heap << " bytes at " << warm_up << " s, " << late_heap << " at " << end << " s";
  }
}

TEST(LongRun, TwoHoursOfABoundedSceneHoldWhatTenMinutesHold) {
  engine::EngineOptions options;
  options.history_symbols = 50;  // reached in the warm-up (a new id every six seconds)
  holds_what_it_held(options, 10 * 60, 2 * 60 * 60);
}

// With the default bound, the histories fill after about six hours of this scene.
TEST(LongRun, TenHoursHoldWhatSevenHoursHoldUnderTheDefaultBounds) {
  const engine::EngineOptions defaults;
  holds_what_it_held(defaults, 7 * 60 * 60, 10 * 60 * 60);
}

}  // namespace
}  // namespace scenekb::kb
