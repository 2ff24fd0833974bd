// Watched queries (WorldModel::watch): a conjunction of conditions whose answers a caller is
// told about as they change, such as the preconditions of a plan's next step.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "scenekb/engine/change_set.h"
#include "scenekb/engine/value.h"

namespace scenekb::kb {

/// One answer: each variable of the query (without its `?`) and its value.
using Answer = std::map<std::string, engine::Constant>;

/// How a watched query's answers changed in one change of the model.
struct WatchUpdate {
  std::uint64_t watch = 0;
  std::vector<Answer> gained;  // answers that hold now and did not before
  std::vector<Answer> lost;    // ... that held and hold no more
  std::size_t answers = 0;     // how many hold now
  /// The change that did it (an observation's, an action's, a reload's): what else changed.
  /// Valid during the callback only (copy the ChangeSet to keep it).
  const engine::ChangeSet* cause = nullptr;
};

using WatchCallback = std::function<void(const WatchUpdate&)>;

}  // namespace scenekb::kb
