#include "scenekb/perception/episode_score.h"

#include <algorithm>
#include <tuple>
#include <variant>

#include "scenekb/kb/geometry.h"

namespace scenekb::perception {

namespace {

const ObjectModel* model_of(const std::vector<ObjectModel>& models, const std::string& name) {
  if (name.empty()) return nullptr;
  for (const ObjectModel& m : models)
    if (m.name == name) return &m;
  return nullptr;
}

bool same_attributes(const ObjectModel* m, const std::string& type, const std::string& color,
                     const std::string& size) {
  return m != nullptr && m->type == type && m->color == color && m->size == size;
}

}  // namespace

std::size_t KbScore::modelled() const {
  return static_cast<std::size_t>(
      std::count_if(blocks.begin(), blocks.end(), [](const BlockMatch& b) { return b.modelled; }));
}

std::size_t KbScore::found() const {
  return static_cast<std::size_t>(std::count_if(
      blocks.begin(), blocks.end(), [](const BlockMatch& b) { return b.modelled && b.kb_id; }));
}

std::size_t KbScore::right() const {
  return static_cast<std::size_t>(
      std::count_if(blocks.begin(), blocks.end(), [](const BlockMatch& b) { return b.right; }));
}

const BlockMatch* KbScore::block(const std::string& name) const {
  for (const BlockMatch& b : blocks)
    if (b.name == name) return &b;
  return nullptr;
}

KbScore score_kb(const std::vector<PlacedObject>& truth, const std::vector<ObjectModel>& models,
                 const std::vector<kb::ObjectState>& objects, const ScoreOptions& options) {
  KbScore score;
  std::vector<const kb::ObjectState*> in_scene;
  for (const kb::ObjectState& o : objects)
    if (o.in_scene) in_scene.push_back(&o);
  // Every pair close enough, nearest first (ties by order placed, then by id: repeatable).
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t b = 0; b < truth.size(); ++b)
    for (std::size_t o = 0; o < in_scene.size(); ++o)
      if (const double d = (truth[b].position - in_scene[o]->position).norm();
          d < options.match_distance)
        pairs.emplace_back(d, b, o);
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> block_taken(truth.size(), false), object_taken(in_scene.size(), false);
  for (const PlacedObject& p : truth)
    score.blocks.push_back({p.name, model_of(models, p.model) != nullptr, std::nullopt, 0, false});
  for (const auto& [d, b, o] : pairs) {
    if (block_taken[b] || object_taken[o]) continue;
    block_taken[b] = object_taken[o] = true;
    BlockMatch& m = score.blocks[b];
    m.kb_id = in_scene[o]->id;
    m.distance = d;
    m.right = same_attributes(model_of(models, truth[b].model), in_scene[o]->type,
                              in_scene[o]->color, in_scene[o]->size);
  }
  for (std::size_t o = 0; o < in_scene.size(); ++o)
    if (!object_taken[o]) score.extra.push_back(in_scene[o]->id);
  return score;
}

std::vector<BlockSightings> sightings(const std::vector<PlacedObject>& truth,
                                      const std::vector<ObjectModel>& models,
                                      const std::vector<kb::Observation>& frame,
                                      const ScoreOptions& options) {
  std::vector<BlockSightings> out(truth.size());
  for (const kb::Observation& o : frame) {
    for (std::size_t b = 0; b < truth.size(); ++b) {
      if (const auto* s = std::get_if<kb::Segment>(&o.what)) {
        out[b].in_segment =
            out[b].in_segment ||
            kb::contains({s->centroid, s->orientation, s->extents}, truth[b].position);
      } else if (const auto* r = std::get_if<kb::Recognition>(&o.what)) {
        if ((r->position - truth[b].position).norm() >= options.match_distance) continue;
        out[b].recognised = true;
        if (same_attributes(model_of(models, truth[b].model), r->type, r->color, r->size)) {
          out[b].recognised_right = true;
          out[b].right_by.insert(r->source);
        }
      }
    }
  }
  return out;
}

}  // namespace scenekb::perception
