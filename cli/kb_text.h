// The world model as `replay` and `run` print it: a change set as sorted atoms, and the
// objects and relations as lines of text.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "scenekb/engine/change_set.h"
#include "scenekb/kb/world_model.h"

namespace scenekb::cli {

/// A change set's atoms as the rule language writes them, sorted, what went in apart from
/// what went out.
struct ChangeText {
  std::vector<std::string> in, out;
};
[[nodiscard]] ChangeText change_text(const kb::WorldModel& model, const engine::ChangeSet& changes);

/// Each object on a line ("  obj1 cube red small confidence 50 in scene, in view"), then
/// "  relations: ..." (or "none"); names quoted where the rule language would quote them.
void print_kb(const kb::WorldModel& model, std::ostream& os);

}  // namespace scenekb::cli
