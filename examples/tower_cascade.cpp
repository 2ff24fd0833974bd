// The engine on its own: a tower of four blocks on a table, its relations derived by rules
// from the blocks' poses. First the top block is lifted away, then the base is pulled out;
// after each step the program prints what changed and asks the engine why.
//
//   build/release/examples/tower_cascade
#include <iostream>
#include <string>

#include "scenekb/engine/engine.h"
#include "tower/tower_rules.h"

namespace {

using scenekb::engine::Batch;
using scenekb::engine::ChangeSet;
using scenekb::engine::Engine;
namespace examples = scenekb::engine::examples;

void print_changes(const Engine& engine, const ChangeSet& changes) {
  for (bool in : {false, true}) {
    for (auto change : changes) {
      if (change.in == in)
        std::cout << "  " << (in ? "+ " : "- ") << engine.format(change.atom) << "\n";
    }
  }
}

void print_relations(const Engine& engine) {
  for (const char* predicate : {"onTable", "on", "stable", "covered", "expected_visible"}) {
    std::cout << "  " << predicate << ":";
    for (auto fact : engine.facts(*engine.find_predicate(predicate))) {
      std::cout << " " << engine.format(engine.atom(fact));
    }
    std::cout << "\n";
  }
}

void remove_block(Engine& engine, const std::string& name, double z) {
  Batch batch;
  batch.retract_fact(examples::block(engine, name))
      .retract_fact(examples::pose(engine, name, 0.3, 0.1, z));
  print_changes(engine, engine.apply(batch));
}

}  // namespace

int main() {
  Engine engine;
  examples::add_tower_rules(engine);
  const double heights[] = {0.0, 0.05, 0.1, 0.15};
  for (int i = 0; i < 4; ++i) {
    examples::place(engine, "b" + std::to_string(i + 1), 0.3, 0.1, heights[i]);
  }
  std::cout << "A tower b1 (bottom) .. b4 (top) on the table:\n";
  print_relations(engine);

  std::cout << "\nThe arm lifts b4 away. What changed:\n";
  remove_block(engine, "b4", heights[3]);
  std::cout << "\nWhy is b3 now expected to be visible?\n";
  std::cout << engine.explain(*engine.find(engine.parse_atom("expected_visible(b3)"))).to_string();

  std::cout << "\nSomeone pulls out the base b1. What cascades:\n";
  remove_block(engine, "b1", heights[0]);
  std::cout << "\nWhy is b3 no longer stable?\n";
  std::cout << engine.why_not(engine.parse_atom("stable(b3)")).to_string();
  std::cout << "\nWhy does on(b3, b2) still hold?\n";
  std::cout << engine.explain(*engine.find(engine.parse_atom("on(b3, b2)"))).to_string();
  return 0;
}
