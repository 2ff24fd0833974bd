// The world model as JSON for planners and tools (schema in docs/world-model.md), built from
// the typed results, so that WorldModel::to_json(), `scenekb replay --json` and `scenekb
// perceive --json` write one schema:
//
//   {"id": "obj1", "type": "cube", "color": "red", "size": "small",
//    "position": [x, y, z], "orientation": [w, x, y, z], "extents": [ex, ey, ez],
//    "confidence": 50.0, "last_seen": 0.1, "in_scene": true, "in_view": true}
//   {"name": "on", "args": ["obj2", "obj1"]}   a relation (numbers as numbers)
//
// The whole state document (state.h, docs/state.schema.json) is made of these.
#pragma once

#include <nlohmann/json.hpp>

#include "scenekb/kb/world_model.h"

namespace scenekb::kb {

[[nodiscard]] nlohmann::ordered_json object_json(const ObjectState& object);
[[nodiscard]] nlohmann::ordered_json relation_json(const Relation& relation);
/// Every object, by id.
[[nodiscard]] nlohmann::ordered_json objects_json(const WorldModel& model);
/// Every relation, sorted.
[[nodiscard]] nlohmann::ordered_json relations_json(const WorldModel& model);

}  // namespace scenekb::kb
