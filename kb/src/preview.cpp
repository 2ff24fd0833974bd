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
        rules::check_ground_atom(f.atom, e, rules, "<what-if>");
        // Only premises change in a what-if, as in the KB: a derived fact follows from them.
        const std::size_t begin = f.atom.find_first_not_of(" \t");
        const std::size_t end = f.atom.find_first_of(" \t(", begin);
        const std::string predicate = f.atom.substr(begin, end - begin);  // checked: an atom
        if (const rules::PredicateInfo* info =
                rules != nullptr ? rules->find_predicate(predicate) : nullptr;
            info != nullptr && info->role == rules::PredicateInfo::Role::kDerived) {
          throw std::invalid_argument("WorldModel::preview: '" + rules::brief(f.atom) +
                                      "' is derived by rules: assert or retract what it is "
                                      "derived from");
        }
        if (f.assert_it) {
          e.assert_fact(rules::parse_ground_atom(f.atom, e, rules, "<what-if>"), {"what-if"});
        } else {
          // A fact the engine has no name for holds nowhere: retracting it changes nothing.
          if (const std::optional<engine::Atom> atom = e.find_atom(f.atom)) e.retract_fact(*atom);
        }
      }
    }
  });
}

}  // namespace scenekb::kb
