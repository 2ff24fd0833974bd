// What the robot did, as plain data: the world model's other input (WorldModel::act). An
// action is an event of the rule file (pick/1, place_on/2, place_on_table/3, fired with the
// source `action`); its effects are premises the file's updates make, so `explain` says
// they came from the action, and a later observation that contradicts one wins
// (docs/world-model.md, "Actions").
#pragma once

#include <stdexcept>
#include <string>
#include <variant>

namespace scenekb::kb {

/// The gripper takes `object` off the table (or off what it stands on).
struct Pick {
  std::string object;
};
/// The gripper puts the object it holds on `base`, centred on its top.
struct PlaceOn {
  std::string object;
  std::string base;
};
/// The gripper puts the object it holds on the table at (x, y), in the table frame.
struct PlaceOnTable {
  std::string object;
  double x = 0;
  double y = 0;
};

struct Action {
  double t = 0;  // seconds, on the observations' clock
  std::variant<Pick, PlaceOn, PlaceOnTable> what;
};

/// Why the world model cannot take `action`, or empty: a time or coordinate that is not
/// finite, an empty object name.
[[nodiscard]] std::string action_problem(const Action& action);

/// The action as the rule file's event writes it: "place_on(obj1, obj2)".
[[nodiscard]] std::string to_string(const Action& action);

/// An action whose preconditions in the rule file do not hold (picking an object that is not
/// in the scene or while holding one, placing one the robot does not hold, on an object that
/// is not in the scene): it changed nothing. what() names the action and the update that
/// would have applied it, with why it did not (the engine's why-not).
class ActionRefused : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace scenekb::kb
