// The record of what an update did: one per match of an update when its event fires. It
// backs `explain` of the premises the match made (their Provenance points at it) and the
// bounded history per symbol (Engine::history). Values are kept as terms and formatted only
// when someone asks, so recording costs a few copies per match, not text.
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "compiled_rule.h"
#include "scenekb/engine/engine.h"

namespace scenekb::engine::internal {

/// What a record needs of the alternative that fired. Shared by all its matches, and kept
/// alive by them after the update is removed or reloaded.
struct AlternativeInfo {
  std::string update;
  std::size_t alternative = 0;  // 0: the update's own `when:`
  SourceLocation location;
  SlotMap slots;                    // the update's variables
  std::vector<char> bound;          // by slot: does this alternative give it a value?
  std::vector<Literal> conditions;  // as written
};

/// An event as it was fired; shared by every match it caused.
struct FiredEvent {
  UpdateRule::On on = UpdateRule::On::kEvent;  // or the fact that went in or out
  Atom event;
  std::string source;
  std::optional<double> time;
};

struct UpdateMatch {
  std::shared_ptr<const AlternativeInfo> alternative;
  std::shared_ptr<const FiredEvent> event;
  std::vector<Term> values;  // by slot
  struct Action {
    bool asserted;  // else retracted
    Atom atom;
  };
  std::vector<Action> actions;
};

/// The record as text. Predicates and symbols are the engine's, which never forgets a name.
UpdateRecord describe(const UpdateMatch& match, const EngineImpl& engine);

/// For each symbol, a ring of the latest matches that made or removed a fact with it as the
/// first argument.
class UpdateHistory {
 public:
  explicit UpdateHistory(std::size_t length) : length_(length) {}
  /// Makes room for `matches` in the rings of their symbols (allocates; changes nothing
  /// anyone can read), so that record() cannot fail. If it throws, rings may have more room
  /// than they need, nothing else.
  void reserve(const std::vector<std::shared_ptr<const UpdateMatch>>& matches);
  /// Records `matches`, in order. @pre reserve(matches) succeeded, and nothing was recorded
  /// since.
  void record(const std::vector<std::shared_ptr<const UpdateMatch>>& matches) noexcept;
  /// Oldest first.
  [[nodiscard]] std::vector<std::shared_ptr<const UpdateMatch>> of(SymbolId symbol) const;

 private:
  struct Ring {
    // Grows (capacity reserved ahead, doubling) until length_, then is overwritten in turn:
    // memory follows the records kept, not the bound.
    std::vector<std::shared_ptr<const UpdateMatch>> slots;
    std::size_t next = 0;  // the slot to overwrite once full
  };
  // The symbols a match is about, each once.
  template <typename F>
  static void for_each_subject(const UpdateMatch& match, F&& f);

  std::size_t length_;
  std::unordered_map<std::uint32_t, Ring> rings_;
};

}  // namespace scenekb::engine::internal
