// A hypothetical batch for WorldModel::preview: observations, actions and facts in or out,
// in order, whose change set is wanted without committing it.
//
//     kb::Hypothesis h;
//     h.act({t, kb::Pick{"obj1"}}).retract("in_scene(obj3)");
//     engine::ChangeSet would = model.preview(h);  // the model is as before
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "scenekb/kb/actions.h"
#include "scenekb/kb/observations.h"

namespace scenekb::kb {

/// A premise asserted or retracted, written as the rule language writes a ground atom
/// (`in_scene(obj1)`); asserted premises get the provenance `what-if`.
struct FactChange {
  std::string atom;
  bool assert_it = true;
};

struct Hypothesis {
  using Step = std::variant<Observation, Action, FactChange>;
  std::vector<Step> steps;

  Hypothesis& observe(Observation o) {
    steps.emplace_back(std::move(o));
    return *this;
  }
  Hypothesis& act(Action a) {
    steps.emplace_back(std::move(a));
    return *this;
  }
  Hypothesis& assert_fact(std::string atom) {
    steps.emplace_back(FactChange{std::move(atom), true});
    return *this;
  }
  Hypothesis& retract(std::string atom) {
    steps.emplace_back(FactChange{std::move(atom), false});
    return *this;
  }
};

}  // namespace scenekb::kb
