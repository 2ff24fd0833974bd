// The record of what an update did: one per match of an update when its event fires. It
// backs `explain` of the premises the match made (their Provenance points at it) and the
// bounded history per symbol (Engine::history). Values are kept as terms and formatted only
// when someone asks, so recording costs a few copies per match, not text.
#pragma once

#include <cstdint>
#include <list>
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
  std::vector<char> from_event;     // by slot: the trigger binds it (its value is in the event)
  std::vector<Literal> conditions;  // as written
  std::vector<TestTrace> tests;     // the tests among them, to show their values
};

/// An event as it was fired; shared by every match it caused.
struct FiredEvent {
  UpdateRule::On on = UpdateRule::On::kEvent;  // or the fact that went in or out
  Atom event;
  std::string source;
  std::optional<double> time;
  /// For a fact that went IN: why it held then (its support, one step), kept because the
  /// fact may be gone by the time someone asks.
  struct Held {
    bool premise = false;  // asserted from outside; `source` says where from
    std::string source;
    std::string rule;  // else the rule that derived it, from `from`
    SourceLocation location;
    std::vector<Atom> from;
  };
  std::optional<Held> held;
};

/// Why `fact` holds, one step: the premise's source or the supporting rule and its in-list.
FiredEvent::Held held_now(const EngineImpl& engine, FactId fact);

struct UpdateMatch {
  std::shared_ptr<const AlternativeInfo> alternative;
  std::shared_ptr<const FiredEvent> event;
  std::vector<Term> values;  // by slot
  struct Action {
    bool asserted;  // else retracted
    Atom atom;
  };
  std::vector<Action> actions;
  // Attribute changes applied after an earlier update's change of the same attribute in the
  // same event: `confidence(a, 60), as update gain left it`.
  std::vector<std::string> composed;
};

/// The record as text. Predicates and symbols are the engine's, which never forgets a name.
UpdateRecord describe(const UpdateMatch& match, const EngineImpl& engine);

/// For each symbol, a ring of the latest matches that made or removed a fact with it as the
/// first argument; for at most `symbols` symbols, so that memory follows the scene and not
/// its history (an object forgotten long ago gives its ring to a new one: the ring written
/// longest ago goes first).
class UpdateHistory {
 public:
  UpdateHistory(std::size_t length, std::size_t symbols) : length_(length), symbols_(symbols) {}
  /// Makes room for `matches` in the rings of their symbols (allocates; changes nothing
  /// anyone can read: the rings to give up for new ones are chosen, and go in record()), so
  /// that record() cannot fail. If it throws, rings may have more room than they need,
  /// nothing else.
  void reserve(const std::vector<std::shared_ptr<const UpdateMatch>>& matches);
  /// Records `matches`, in order. @pre reserve(matches) succeeded, and nothing was recorded
  /// since.
  void record(const std::vector<std::shared_ptr<const UpdateMatch>>& matches) noexcept;
  /// Oldest first.
  [[nodiscard]] std::vector<std::shared_ptr<const UpdateMatch>> of(SymbolId symbol) const;
  /// How many symbols have a ring, and how many records the rings hold.
  [[nodiscard]] std::size_t symbols() const { return rings_.size(); }
  [[nodiscard]] std::size_t records() const;

 private:
  struct Ring {
    // Grows (capacity reserved ahead, doubling) until length_, then is overwritten in turn:
    // memory follows the records kept, not the bound.
    std::vector<std::shared_ptr<const UpdateMatch>> slots;
    std::size_t next = 0;                         // the slot to overwrite once full
    std::list<std::uint32_t>::iterator in_order;  // its place in written_
  };
  // The symbols a match is about, each once.
  template <typename F>
  static void for_each_subject(const UpdateMatch& match, F&& f);

  std::size_t length_;
  std::size_t symbols_;
  std::unordered_map<std::uint32_t, Ring> rings_;
  std::list<std::uint32_t> written_;     // the rings' symbols, the one written longest ago first
  std::vector<std::uint32_t> to_evict_;  // chosen by reserve(), erased by record()
};

}  // namespace scenekb::engine::internal
