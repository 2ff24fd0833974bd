// The KB's state for a task planner, as one typed value: what WorldModel::state() reads back,
// written and read as versioned JSON (docs/state.schema.json), and exported as a PDDL
// blocks-world problem or as ASP facts for clingo.
//
//     kb::SceneState s = model.state();
//     std::string json = kb::to_json_text(s);           // read back: kb::parse_state(json)
//     std::string problem = kb::to_pddl(s, {.goal = "(and (on obj1 obj2))"});
//     std::string facts = kb::to_asp(s);
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenekb/kb/world_model.h"
#include "scenekb/rules/diagnostics.h"

namespace scenekb::kb {

/// The blocks-world view of the scene, read from the rule file's predicates clear/1,
/// holding/1, handempty/0 and unsupported/1 (rules/tabletop.yaml derives them; a file without
/// one has none of it).
struct BlocksWorld {
  std::vector<std::string> clear;    // nothing on it, in the scene
  std::vector<std::string> holding;  // in the gripper
  bool handempty = false;
  std::vector<std::string> unsupported;  // in the scene, on nothing
  friend bool operator==(const BlocksWorld&, const BlocksWorld&) = default;
};

struct SceneState {
  /// The JSON schema's version: a reader refuses others.
  static constexpr int kVersion = 1;
  std::optional<double> t;           // the model's clock
  std::vector<ObjectState> objects;  // every object known, by id
  std::vector<Relation> relations;   // the exported relations that hold, sorted
  BlocksWorld blocks;
};

bool operator==(const ObjectState& a, const ObjectState& b);
bool operator==(const SceneState& a, const SceneState& b);

/// A state document that is not one: what() says where (file:line:col, or the JSON path of
/// a field: `objects[2].position`).
class StateFormatError : public rules::InputError {
  using rules::InputError::InputError;
};

[[nodiscard]] nlohmann::ordered_json to_json(const SceneState& state);
/// As compact JSON text; numbers so that they read back as the same doubles.
[[nodiscard]] std::string to_json_text(const SceneState& state);
/// Reads a state document. `name` is what errors call it. @throws StateFormatError for text
/// that is not JSON, another schema or version, a missing or mistyped field, a number that is
/// not finite, a quaternion of zero length.
[[nodiscard]] SceneState parse_state(std::string_view text, const std::string& name = "<state>");

struct PddlProblem {
  std::string name = "scene";
  std::string domain = "blocksworld";  // examples/planning/blocksworld.pddl
  /// The goal's formula, as PDDL writes it: "(and (on obj1 obj2) (on obj2 obj3))": one
  /// parenthesised formula, its parentheses balanced. Empty: `(and)`, true already.
  std::string goal;
};

/// What is wrong with `problem`'s name, domain or goal for PDDL, or empty: a name that is not
/// a PDDL name, a goal that is not one balanced parenthesised formula.
[[nodiscard]] std::string pddl_problem_problem(const PddlProblem& problem);

/// The scene as a problem of the classic blocks-world domain: the objects in the scene or in
/// the gripper, named by their ids, and (on a b), (ontable a), (clear a), (holding a),
/// (handempty). @throws std::invalid_argument for an id PDDL cannot name (it must start with
/// a letter and hold only letters, digits, '-' and '_'), or a pddl_problem_problem().
[[nodiscard]] std::string to_pddl(const SceneState& state, const PddlProblem& problem = {});

/// The scene as ASP facts for clingo: object(O). type(O,T). color(O,C). size(O,S).
/// in_scene(O). on(A,B). on_table(O). clear(O). holding(O). handempty. unsupported(O).
/// Names that are not plain lower-case identifiers (or are `not`) are quoted strings.
/// @throws std::invalid_argument for a name with a control character (ASP strings cannot
/// hold one).
[[nodiscard]] std::string to_asp(const SceneState& state);

}  // namespace scenekb::kb
