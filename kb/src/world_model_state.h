// WorldModel's state, shared by the files that implement it: world_model.cpp (observations
// and reading the KB), act.cpp (actions), preview.cpp (what-if) and watches.cpp.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "scenekb/kb/builtins.h"
#include "scenekb/kb/world_model.h"

namespace scenekb::kb {

/// An event of the rule file's contract with the model (docs/world-model.md).
struct Event {
  const char* name;
  int arity;
};
inline constexpr Event kRecognition{"recognition", 15};
inline constexpr Event kSegment{"segment", 14};
inline constexpr Event kCameraMoved{"camera_moved", 9};
inline constexpr Event kTick{"tick", 0};
inline constexpr Event kPick{"pick", 1};
inline constexpr Event kPlaceOn{"place_on", 2};
inline constexpr Event kPlaceOnTable{"place_on_table", 3};

/// A watched query: a derived predicate of its own (`watch_1`), maintained by the engine
/// like any other, whose facts are the answers.
struct WatchedQuery {
  std::string text;  // as given, for messages
  engine::RuleId rule;
  engine::PredicateId head;
  std::vector<std::string> variables;  // the head's arguments, in order
  WatchCallback callback;
};

/// An event to fire: the atom and the source of its provenance.
struct FiredAs {
  engine::Atom atom;
  std::string source;
};

struct WorldModel::State {
  explicit State(engine::EngineOptions options) : clock(options.clock), engine(std::move(options)) {
    add_geometry(engine.builtins());  // before any rule is compiled
  }
  std::string clock;  // the clock predicate's name (EngineOptions::clock)
  engine::Engine engine;
  std::optional<rules::LiveRules> live;
  std::vector<std::string> paths;
  // A deque: a listener may subscribe another while it is called, and a deque's elements stay
  // where they are when it grows (a vector's would move, the running listener with them).
  std::deque<Listener> listeners;
  bool notifying = false;  // a listener (or a watch's callback) is being called
  std::map<std::uint64_t, WatchedQuery> watches;
  std::unordered_map<engine::PredicateId::Underlying, std::uint64_t> watch_of_predicate;
  std::uint64_t next_watch = 1;

  /// Calls every listener, then every watch whose answers changed, with `changes`. A
  /// listener may subscribe another (called from the next change on) and read the model;
  /// changing it from one is refused, since it would nest change sets inside change sets
  /// (and could recurse without end).
  void notify(const engine::ChangeSet& changes);
  void refuse_if_notifying(const char* what) const {
    if (notifying)
      throw std::logic_error(std::string("WorldModel::") + what +
                             " was called from a listener: a listener may read the model and "
                             "subscribe, not change it");
  }

  std::optional<engine::PredicateId> find(const char* name) const {
    return engine.find_predicate(name);
  }
  engine::Constant constant(engine::Term t) const {
    if (t.is_symbol()) return engine::Constant::symbol(engine.symbols().name(t.as_symbol()));
    if (t.is_int()) return t.as_int();
    return t.as_float();
  }
  /// The rule file's event `e`. @throws RuleFileError if the file does not declare it.
  engine::PredicateId event(const Event& e) const;
  // The IN facts of `name`, or none if the rule file has no such predicate.
  std::vector<engine::FactId> facts(const char* name) const {
    auto p = find(name);
    return p ? engine.facts(*p) : std::vector<engine::FactId>{};
  }
  /// The event an observation fires. @throws std::invalid_argument for an observation with
  /// an observation_problem(), RuleFileError for an event the file lacks.
  FiredAs event_of(const Observation& observation);
  /// ... and an action. @throws std::invalid_argument, RuleFileError.
  FiredAs event_of(const Action& action);
  /// Fires an action's event (observe's counterpart), in the engine only.
  /// @throws ActionRefused if it would change nothing but the clock: nothing changes then
  /// (inside a what-if, the what-if puts back the clock).
  engine::ChangeSet fire_action(const Action& action, bool inside_what_if = false);
};

}  // namespace scenekb::kb
