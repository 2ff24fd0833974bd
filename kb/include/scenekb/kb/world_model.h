// scenekb::kb::WorldModel: the tabletop world model a robot (or a planner) embeds. It loads a
// rule file (rules/tabletop.yaml, or a user's copy) into an engine with the domain's
// built-ins, turns each observation into an event fired at its time, and answers questions
// about the scene: the objects, their relations, why a fact holds or does not.
//
//     kb::WorldModel model("rules/tabletop.yaml");
//     engine::ChangeSet changes = model.observe(observation);
//     for (const kb::ObjectState& o : model.objects()) ...
//     std::cout << model.explain("on(obj2, obj1)");
//
// The rule file is the policy; this class only translates. Its contract with the file is
// four events (docs/world-model.md): recognition/15, segment/14, camera_moved/9 and tick/0
// (and, for act(), pick/1, place_on/2 and place_on_table/3), the predicates it reads back
// into ObjectState (object, type, color, size, pose, extents, confidence, last_seen,
// in_scene, inView) and into state()'s blocks-world view (clear, holding, handempty,
// unsupported), and the relations the file exports (`export: [on, onTable, near]`). Not
// thread-safe, like the engine.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "scenekb/engine/engine.h"
#include "scenekb/kb/actions.h"
#include "scenekb/kb/hypothesis.h"
#include "scenekb/kb/observations.h"
#include "scenekb/kb/watch.h"
#include "scenekb/rules/diagnostics.h"
#include "scenekb/rules/live_rules.h"

namespace scenekb::kb {

struct SceneState;  // state.h

/// A rule file that does not load, or does not declare what the model needs: what() is the
/// diagnostics, formatted with their source lines.
class RuleFileError : public rules::InputError {
  using rules::InputError::InputError;
};

/// What the model believes about one object, read back from the rule file's predicates
/// (object, type, color, size, pose, extents, confidence, last_seen, in_scene, inView); what
/// the file has no fact of keeps its default.
struct ObjectState {
  std::string id;
  std::string type, color, size;  // empty if the KB has none
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
  double confidence = 0;
  std::optional<double> last_seen;  // seconds
  bool in_scene = false;
  bool in_view = false;
};

/// A relation that holds: a fact of a predicate the rule file exports (`export:`), such as
/// on(obj2, obj1) or a user's stack_height(obj1, 3).
struct Relation {
  std::string name;
  std::vector<engine::Constant> args;

  /// As the rule language writes it: "on(obj2, obj1)".
  [[nodiscard]] std::string to_string() const;
  friend bool operator==(const Relation&, const Relation&) = default;
  friend bool operator<(const Relation& a, const Relation& b) {
    return a.name != b.name ? a.name < b.name : a.args < b.args;
  }
};

class WorldModel {
 public:
  /// Loads `rules_path` (and what it includes). @throws RuleFileError.
  explicit WorldModel(const std::string& rules_path, engine::EngineOptions options = {});
  /// Loads several rule files as one (later ones override parameters of earlier ones and may
  /// add rules, as `include:` does). @throws RuleFileError, also for none.
  explicit WorldModel(std::vector<std::string> rule_files, engine::EngineOptions options = {});
  ~WorldModel();
  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;

  /// Fires the observation's event at its time and returns what changed. All or nothing:
  /// @throws std::invalid_argument for an observation with an observation_problem();
  /// engine::EngineError (a time earlier than the last one, a resource limit), and the model
  /// is then as it was; RuleFileError if a reload removed the observation's event.
  engine::ChangeSet observe(const Observation& observation);
  /// A frame's observations in order; the net change of all of them. If one throws, those
  /// before it stay applied (each observation is one step), and the exception goes on.
  engine::ChangeSet observe(std::span<const Observation> frame);

  /// Tells the model what the robot did (pick, place on an object or on the table), at the
  /// action's time: the rule file's updates for the action's event make its effects, as
  /// premises whose provenance is the action (`explain` shows it), and listeners and watches
  /// hear of it as of an observation. A later observation that contradicts an effect wins
  /// (docs/world-model.md, "Actions"). All or nothing.
  /// @throws std::invalid_argument for an action with an action_problem(); ActionRefused if
  /// the file's conditions for it do not hold (nothing changes, not even the clock);
  /// RuleFileError if the file has no such event; engine::EngineError as observe().
  engine::ChangeSet act(const Action& action);

  /// What `hypothesis` would change, committed nothing: its observations, actions and facts
  /// in or out are applied in order and undone (Engine::what_if), so the model is exactly as
  /// before (listeners are not called). The change set is the one committing the same steps
  /// then gives; watched queries' facts (`watch_1`) are in it. @throws what the steps would
  /// (then nothing has changed either), rules::QueryError for a fact that does not parse,
  /// std::invalid_argument for a fact of a derived predicate (only premises go in or out).
  engine::ChangeSet preview(const Hypothesis& hypothesis);

  /// Watches a conjunction of conditions written as in a rule's `when:` (`on(?a, ?b),
  /// clear(?a)`, with the file's parameters, built-ins and `not`): `callback` is called after
  /// every change of the model (observation, action, reload) that changes its answers, with
  /// what was gained and lost. The query is a derived rule of its own (`watch_N(?a, ?b)`),
  /// so keeping it costs what its rule costs on each change and nothing for predicates it
  /// does not read. Its answers bind each variable it names outside an aggregate.
  /// @throws RuleFileError for a query that does not compile (diagnostics at its column),
  /// std::logic_error from a listener.
  std::uint64_t watch(std::string_view conditions, WatchCallback callback);
  /// The same, for conditions built in C++ (engine::RuleBuilder's literals).
  std::uint64_t watch(const std::vector<engine::Literal>& conditions, WatchCallback callback);
  /// Stops a watch (its rule goes, and its facts). @throws std::invalid_argument for an id
  /// that is not watched.
  void unwatch(std::uint64_t watch);
  /// The answers that hold now, sorted. @throws std::invalid_argument as unwatch().
  [[nodiscard]] std::vector<Answer> answers(std::uint64_t watch) const;

  /// Every object the model knows (in the scene or remembered), by id.
  [[nodiscard]] std::vector<ObjectState> objects() const;
  /// The object of that id, as objects() has it; none if the model knows no such object.
  /// Costs what looking up its attributes costs, not the KB's size.
  [[nodiscard]] std::optional<ObjectState> object(std::string_view id) const;
  /// The facts of the exported predicates that hold (rules/tabletop.yaml exports on,
  /// onTable and near), sorted by name, then arguments.
  [[nodiscard]] std::vector<Relation> relations() const;
  /// The predicates the rule file exports, in the order it names them.
  [[nodiscard]] std::vector<std::string> exported() const;
  /// Every rule file read, included ones first: what an output must not overwrite.
  [[nodiscard]] std::vector<std::string> rule_files() const;
  /// The rule set in effect (its predicates, exports, files).
  [[nodiscard]] const rules::RuleSet* rule_set() const;

  /// Called with the change set of every observation (and reload) that changed something,
  /// after it is applied. A listener may read the model and subscribe others (called from
  /// the next change on); observe() or reload() from a listener throws std::logic_error.
  using Listener = std::function<void(const engine::ChangeSet&)>;
  void subscribe(Listener listener);

  /// Why `atom` (e.g. "on(obj2, obj1)") holds: its justification tree, as text; "X does not
  /// hold" if it does not. Asking changes nothing (not even which names fresh identifiers
  /// get). @throws engine::ParseError for an atom that does not parse, engine::ArityError
  /// for a known predicate with another number of arguments.
  [[nodiscard]] std::string explain(std::string_view atom) const;
  /// Why `atom` does not hold: for each rule that could derive it, what fails.
  [[nodiscard]] std::string why_not(std::string_view atom) const;
  /// What happened to `id` ("obj3"): the latest update matches that made or removed a fact
  /// about it, oldest first, each with its event, source, time, bindings and what its
  /// conditions saw (EngineOptions::history_length of them).
  [[nodiscard]] std::vector<engine::UpdateRecord> history(std::string_view id) const;
  /// The KB for a planner, typed (state.h): the clock, every object, the exported
  /// relations and the blocks-world view (clear, holding, handempty, unsupported).
  [[nodiscard]] SceneState state() const;
  /// state() as JSON, schema `scenekb.state` version 1 (docs/state.schema.json); parse_state()
  /// reads it back.
  [[nodiscard]] std::string to_json() const;
  /// The dependency graph of facts and justifications, as Graphviz DOT.
  [[nodiscard]] std::string to_dot() const;

  /// Reloads the rule files: only rules and updates that changed are touched (LiveRules). A
  /// reloaded file that no longer declares one of the four events is applied, and observe()
  /// then throws RuleFileError for that kind of observation.
  rules::LiveRules::Result reload();

  [[nodiscard]] engine::Engine& engine();
  [[nodiscard]] const engine::Engine& engine() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace scenekb::kb
