#include "scenekb/kb/json_export.h"

namespace scenekb::kb {

namespace {

using Json = nlohmann::ordered_json;

Json constant_json(const engine::Constant& c) {
  if (c.is_symbol()) return c.symbol_name();
  if (c.is_int()) return c.int_value();
  return c.float_value();
}

}  // namespace

Json object_json(const ObjectState& o) {
  Json j;
  j["id"] = o.id;
  j["type"] = o.type;
  j["color"] = o.color;
  j["size"] = o.size;
  j["position"] = {o.position.x(), o.position.y(), o.position.z()};
  j["orientation"] = {o.orientation.w(), o.orientation.x(), o.orientation.y(), o.orientation.z()};
  j["extents"] = {o.extents.x(), o.extents.y(), o.extents.z()};
  j["confidence"] = o.confidence;
  j["last_seen"] = o.last_seen ? Json(*o.last_seen) : Json(nullptr);
  j["in_scene"] = o.in_scene;
  j["in_view"] = o.in_view;
  return j;
}

Json relation_json(const Relation& r) {
  Json args = Json::array();
  for (const engine::Constant& a : r.args) args.push_back(constant_json(a));
  return {{"name", r.name}, {"args", std::move(args)}};
}

Json objects_json(const WorldModel& model) {
  Json out = Json::array();
  for (const ObjectState& o : model.objects()) out.push_back(object_json(o));
  return out;
}

Json relations_json(const WorldModel& model) {
  Json out = Json::array();
  for (const Relation& r : model.relations()) out.push_back(relation_json(r));
  return out;
}

}  // namespace scenekb::kb
