// WorldModel::preview: a hypothetical batch run inside Engine::what_if.
#include "scenekb/rules/query.h"
#include "world_model_state.h"

namespace scenekb::kb {

engine::ChangeSet WorldModel::preview(const Hypothesis& hypothesis) {
  State& s = *state_;
  s.refuse_if_notifying("preview");
  const rules::RuleSet* rules = s.live->current();
  return s.engine.what_if([&](engine::Engine& e) {
    for (const Hypothesis::Step& step : hypothesis.steps) {
      if (const auto* o = std::get_if<Observation>(&step)) {
        FiredAs fired = s.event_of(*o);
        e.fire(fired.atom, {fired.source, o->t});
      } else if (const auto* a = std::get_if<Action>(&step)) {
        s.fire_action(*a, true);
      } else {
        const auto& f = std::get<FactChange>(step);
        if (f.assert_it) {
          e.assert_fact(rules::parse_ground_atom(f.atom, e, rules, "<what-if>"), {"what-if"});
        } else {
          rules::check_ground_atom(f.atom, e, rules, "<what-if>");
          // A fact the engine has no name for holds nowhere: retracting it changes nothing.
          if (const std::optional<engine::Atom> atom = e.find_atom(f.atom)) e.retract_fact(*atom);
        }
      }
    }
  });
}

}  // namespace scenekb::kb
