// A program outside the scenekb tree, built against the installed package.
#include <iostream>

#include "scenekb/engine/engine.h"

int main() {
  using namespace scenekb::engine;  // NOLINT(google-build-using-namespace): a tiny program
  Engine engine;
  engine.add_rule(
      RuleBuilder("covered_by").when("on", {any(), var("B")}).then("covered", {var("B")}));
  ChangeSet changes = engine.assert_fact(engine.parse_atom("on(b2, b1)"));
  for (Change c : changes) std::cout << (c.in ? "+" : "-") << engine.format(c.atom) << "\n";
  return 0;
}
