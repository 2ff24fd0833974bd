// How right a world model is about the table, as the experiments measure it: each
// placed block matched to a KB object in the scene within 3 cm of its centre (one to one,
// nearest pairs first); a match is right when the object has the block's type, colour and
// size; KB objects in the scene matched to no block are extra. And, per block, which
// source saw it on a frame, so that a loss can be told a perception loss or a rule loss.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scenekb/kb/observations.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/scenario_state.h"

namespace scenekb::perception {

struct ScoreOptions {
  double match_distance = 0.03;  // metres, centre to centre
};

/// A placed object and the KB object it was matched to, if any.
struct BlockMatch {
  std::string name;                  // the scenario's
  bool modelled = false;             // of a model the recognisers know (not clutter)
  std::optional<std::string> kb_id;  // none: not found
  double distance = 0;               // metres, when found
  bool right = false;                // found with the block's type, colour and size
};

struct KbScore {
  std::vector<BlockMatch> blocks;  // in the order placed
  std::vector<std::string> extra;  // in-scene KB objects matched to no block, by id
  /// Of the modelled blocks (a shape of its own is not counted).
  [[nodiscard]] std::size_t modelled() const;
  [[nodiscard]] std::size_t found() const;
  [[nodiscard]] std::size_t right() const;
  [[nodiscard]] const BlockMatch* block(const std::string& name) const;
};

/// The KB's objects against the table's truth. A block's attributes are its model's (a
/// shape of its own has none to be right about: `right` stays false).
[[nodiscard]] KbScore score_kb(const std::vector<PlacedObject>& truth,
                               const std::vector<ObjectModel>& models,
                               const std::vector<kb::ObjectState>& objects,
                               const ScoreOptions& options = {});

/// What the sources of one frame said about a block.
struct BlockSightings {
  bool in_segment = false;        // its centre in a segment's box
  bool recognised = false;        // a recognition (any source) within the match distance
  bool recognised_right = false;  // ... with the block's type, colour and size
  /// The sources of those right recognitions, by name.
  std::set<std::string> right_by;
};

/// For each block of `truth` (in order), what the frame's observations said of it.
[[nodiscard]] std::vector<BlockSightings> sightings(const std::vector<PlacedObject>& truth,
                                                    const std::vector<ObjectModel>& models,
                                                    const std::vector<kb::Observation>& frame,
                                                    const ScoreOptions& options = {});

}  // namespace scenekb::perception
