// WorldModel::act: the robot's actions as events of the rule file. What an action does is
// the file's updates (pick_takes_it_out_of_the_scene, place_on_sets_the_pose, ...); this
// only translates, and refuses an action none of them applies to.
#include <cmath>

#include "scenekb/kb/actions.h"
#include "world_model_state.h"

namespace scenekb::kb {

namespace {

const std::string& object_of(const Action& action) {
  return std::visit([](const auto& a) -> const std::string& { return a.object; }, action.what);
}

}  // namespace

std::string action_problem(const Action& action) {
  if (!std::isfinite(action.t)) return "the action's time is not a finite number";
  if (object_of(action).empty()) return "the action names no object";
  if (const auto* p = std::get_if<PlaceOn>(&action.what); p != nullptr && p->base.empty())
    return "place_on names no object to place it on";
  if (const auto* p = std::get_if<PlaceOnTable>(&action.what);
      p != nullptr && !(std::isfinite(p->x) && std::isfinite(p->y)))
    return "place_on_table has a coordinate that is not a finite number";
  return "";
}

std::string to_string(const Action& action) {
  const auto number = [](double v) { return engine::Constant(v).to_text(); };
  const auto name = [](const std::string& s) { return engine::Constant::symbol(s).to_text(); };
  if (const auto* p = std::get_if<Pick>(&action.what)) return "pick(" + name(p->object) + ")";
  if (const auto* p = std::get_if<PlaceOn>(&action.what))
    return "place_on(" + name(p->object) + ", " + name(p->base) + ")";
  const auto& p = std::get<PlaceOnTable>(action.what);
  return "place_on_table(" + name(p.object) + ", " + number(p.x) + ", " + number(p.y) + ")";
}

FiredAs WorldModel::State::event_of(const Action& action) {
  if (std::string problem = action_problem(action); !problem.empty())
    throw std::invalid_argument("WorldModel::act: " + problem);
  FiredAs fired;
  fired.source = "action";
  fired.atom.args.push_back(engine.symbol(object_of(action)));
  if (std::holds_alternative<Pick>(action.what)) {
    fired.atom.predicate = event(kPick);
  } else if (const auto* p = std::get_if<PlaceOn>(&action.what)) {
    fired.atom.predicate = event(kPlaceOn);
    fired.atom.args.push_back(engine.symbol(p->base));
  } else {
    const auto& t = std::get<PlaceOnTable>(action.what);
    fired.atom.predicate = event(kPlaceOnTable);
    fired.atom.args.push_back(engine::Term::real(t.x));
    fired.atom.args.push_back(engine::Term::real(t.y));
  }
  return fired;
}

namespace {

// Whether an action's change set changes anything but the clock.
bool effective(const engine::Engine& engine, const std::string& clock_name,
               const engine::ChangeSet& changes) {
  const std::optional<engine::PredicateId> clock = engine.find_predicate(clock_name);
  for (const engine::Change c : changes) {
    if (!clock || c.atom.predicate != *clock) return true;
  }
  return false;
}

ActionRefused refusal(const Action& action, const std::string& event, const rules::RuleSet* rules) {
  std::string updates;
  if (rules != nullptr) {
    for (const engine::UpdateRule& u : rules->updates()) {
      if (u.trigger.predicate != event) continue;
      updates += (updates.empty() ? "" : ", ") + u.name + " (" + u.location.to_string() + ")";
    }
  }
  return ActionRefused("WorldModel::act: " + to_string(action) +
                       " at t=" + engine::Constant(action.t).to_text() +
                       " changed nothing: the conditions of " +
                       (updates.empty() ? std::string("no update (the rule file has none for it)")
                                        : "its updates " + updates) +
                       " do not hold now (their conditions are at those places)");
}

}  // namespace

engine::ChangeSet WorldModel::State::fire_action(const Action& action, bool inside_what_if) {
  FiredAs fired = event_of(action);
  const engine::Provenance provenance{fired.source, action.t};
  const std::string& event = engine.predicate_name(fired.atom.predicate);
  const std::string& clock_name = clock;
  // What the action changes beyond what time passing changes (rules read the clock): the
  // clock is moved to the action's time first, then the action fired at that time.
  const auto effects = [&](engine::Engine& e) {
    engine::ChangeSet passing;
    const std::optional<engine::PredicateId> clock =
        clock_name.empty() ? std::nullopt : e.find_predicate(clock_name);
    if (clock && e.now() && action.t > *e.now()) {
      passing =
          e.assert_fact(engine::Atom{*clock, {engine::Term::real(action.t)}}, {"clock", action.t});
    }
    return std::pair(passing, e.fire(fired.atom, provenance));
  };
  if (inside_what_if) {
    // The what-if puts everything back, a refused action's clock included.
    auto [passing, changes] = effects(engine);
    if (!effective(engine, clock_name, changes)) throw refusal(action, event, live->current());
    return engine::ChangeSet::compose(passing, changes);
  }
  // Tried first, so that a refused action changes nothing at all, not even the clock. An
  // action is one event among many observations: trying it costs what it changes.
  bool does_something = false;
  engine.what_if(
      [&](engine::Engine& e) { does_something = effective(e, clock_name, effects(e).second); });
  if (!does_something) throw refusal(action, event, live->current());
  return engine.fire(fired.atom, provenance);
}

engine::ChangeSet WorldModel::act(const Action& action) {
  State& s = *state_;
  s.refuse_if_notifying("act");
  engine::ChangeSet changes = s.fire_action(action);
  if (!changes.empty()) s.notify(changes);
  return changes;
}

}  // namespace scenekb::kb
