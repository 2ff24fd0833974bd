// A program outside the scenekb tree, built against the installed package.
#include <iostream>

#include "scenekb/engine/engine.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/rules/rule_set.h"

int main() {
  using namespace scenekb::engine;  // NOLINT(google-build-using-namespace): a tiny program
  Engine engine;
  engine.add_rule(
      RuleBuilder("covered_by").when("on", {any(), var("B")}).then("covered", {var("B")}));
  ChangeSet changes = engine.assert_fact(engine.parse_atom("on(b2, b1)"));
  for (Change c : changes) std::cout << (c.in ? "+" : "-") << engine.format(c.atom) << "\n";
  // The rule language, from the same package.
  Engine from_file;
  scenekb::rules::LoadResult loaded = scenekb::rules::load_rule_text(
      "consumer.yaml",
      "version: 1\npredicates:\n  block: [symbol]\nrules:\n  known:\n    when: block(?b)\n"
      "    then: known(?b)\n");
  if (!loaded.rules) return 1;
  loaded.rules->install(from_file);
  from_file.assert_fact(from_file.parse_atom("block(b7)"));
  if (from_file.holds(from_file.parse_atom("known(b7)"))) std::cout << "known(b7)\n";
  // The world model on the installed tabletop rules: a cube on the table.
  scenekb::kb::WorldModel model(TABLETOP_RULES);
  scenekb::kb::Recognition cube;
  cube.source = "consumer";
  cube.type = "cube";
  cube.position = {0, 0, 0.025};
  cube.extents = {0.05, 0.05, 0.05};
  cube.similarity = 1;
  model.observe(scenekb::kb::Observation{0, cube});
  for (const scenekb::kb::Relation& r : model.relations()) std::cout << r.to_string() << "\n";
  return 0;
}
