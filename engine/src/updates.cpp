// fire(): event-triggered update rules. Their effects are premise changes (o-support): they
// persist until something changes them, unlike derivations.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "atomically.h"
#include "engine_impl.h"

namespace scenekb::engine {

using internal::ArgOp;
using internal::EngineImpl;

namespace {

// An attribute of one key: `confidence(obj3)`.
struct AttributeKey {
  PredicateId predicate;
  std::vector<Term> key;
  friend bool operator==(const AttributeKey&, const AttributeKey&) = default;
};
struct AttributeKeyHash {
  std::size_t operator()(const AttributeKey& k) const {
    std::uint64_t h = k.predicate.value();
    for (Term t : k.key) h = h * 0x100000001B3ULL ^ t.hash();
    return static_cast<std::size_t>(h);
  }
};

// What the update rules triggered by an event do: the premise changes, and a record of each
// match (what it saw and did) for explain and the history.
struct Collected {
  Batch batch;
  std::vector<std::shared_ptr<const internal::UpdateMatch>> matches;
};

// The updates triggered by `event` (fired, or a fact that went `on` IN or OUT), matched
// against the state now (during an event: the event holds, and so does what follows from
// it), added to `out`.
void collect_updates(EngineImpl& e, const Atom& event, UpdateRule::On on,
                     const Provenance& provenance, Collected& out) {
  Batch& batch = out.batch;
  std::shared_ptr<const internal::FiredEvent> fired;  // made at the first match
  // The attributes changed so far by this event's matches: their values, and by which update.
  std::unordered_map<AttributeKey, std::pair<Term, const std::string*>, AttributeKeyHash> changed;
  // Every update sees the same state: all matches are computed first, then applied.
  for (internal::CompiledUpdate& u : e.updates()) {
    if (!u.alive || u.source.on != on || u.trigger != event.predicate) continue;
    std::vector<Term> slots(u.slots.names.size());
    bool matches = true;
    for (std::size_t i = 0; i < u.trigger_args.size() && matches; ++i) {
      const ArgOp& op = u.trigger_args[i];
      if (op.kind == ArgOp::Kind::kBind) {
        slots[op.value] = event.args[i];
      } else if (op.kind == ArgOp::Kind::kCheckSlot) {
        matches = event.args[i] == slots[op.value];
      } else if (op.kind == ArgOp::Kind::kCheckConst) {
        matches = event.args[i] == u.constants[op.value];
      }
    }
    if (!matches) continue;
    // The first branch with a match fires; the alternatives after it are not tried.
    for (std::size_t b = 0; b < u.branches.size(); ++b) {
      const internal::CompiledUpdate::Branch& branch = u.branches[b];
      std::vector<Term> branch_slots = slots;
      bool matched = false;
      e.match_query(branch.plan, u.constants, branch_slots, [&](const std::vector<Term>& found) {
        matched = true;
        if (!fired) {
          auto made = std::make_shared<internal::FiredEvent>(
              internal::FiredEvent{on, event, provenance.source, provenance.time, {}});
          if (on == UpdateRule::On::kIn) {
            if (const std::optional<FactId> f = e.find(event.predicate, event.args)) {
              made->held = internal::held_now(e, *f);
            }
          }
          fired = std::move(made);
        }
        auto record = std::make_shared<internal::UpdateMatch>();
        record->alternative = branch.info;
        record->event = fired;
        // The source is the record; explain reads it from there.
        const Provenance source{{}, provenance.time, record};
        // Fresh identifiers first: every action of this match sees the same ones.
        std::vector<Term> values = found;
        for (const auto& [slot, prefix] : branch.fresh) {
          values[slot] = Term::symbol(e.fresh_symbol(prefix));
        }
        for (std::size_t a = 0; a < branch.actions.size(); ++a) {
          const internal::CompiledAction& action = branch.actions[a];
          Atom atom{action.predicate, std::vector<Term>(action.args.size())};
          std::vector<bool> wild = action.wildcard;
          bool ok = true;
          for (std::size_t i = 0; i < action.args.size() && ok; ++i) {
            if (wild[i]) continue;
            std::string error;
            bool evaluated = action.args[i].evaluate(values.data(), atom.args[i], &error);
            if (evaluated && atom.args[i].is_float() && !std::isfinite(atom.args[i].as_float())) {
              evaluated = false;
              error = "the value is not a finite number";
            }
            if (!evaluated) {
              ok = false;
              const Action& src = u.written_actions(b)[a];
              e.record_issue({u.source.name,
                              src.location.known() ? src.location : u.source.location,
                              "action on '" + src.predicate + "': " + error});
            }
          }
          if (!ok) continue;
          if (action.kind == Action::Kind::kAssert) {
            const int key = e.pred(action.predicate).functional_key;
            if (key >= 0 && static_cast<std::size_t>(key) + 1 == atom.args.size()) {
              AttributeKey k{action.predicate, {atom.args.begin(), atom.args.begin() + key}};
              auto before = changed.find(k);
              if (before != changed.end() && action.previous_slot >= 0) {
                // Composed: this change applies to the value the earlier one left.
                std::vector<Term> again = values;
                again[static_cast<std::size_t>(action.previous_slot)] = before->second.first;
                std::string error;
                Term v;
                if (action.args.back().evaluate(again.data(), v, &error) &&
                    !(v.is_float() && !std::isfinite(v.as_float()))) {
                  Atom seen{action.predicate, k.key};
                  seen.args.push_back(before->second.first);
                  record->composed.push_back(e.format(seen.predicate, seen.args) + ", as update " +
                                             *before->second.second + " left it");
                  atom.args.back() = v;
                } else {
                  const Action& src = u.written_actions(b)[a];
                  e.record_issue(
                      {u.source.name, src.location.known() ? src.location : u.source.location,
                       "action on '" + src.predicate +
                           "': " + (error.empty() ? "the value is not a finite number" : error)});
                  continue;
                }
              }
              changed[std::move(k)] = {atom.args.back(), &u.source.name};
            }
            record->actions.push_back({true, atom});
            batch.assert_fact(std::move(atom), source);
            continue;
          }
          bool has_wildcard = false;
          for (bool w : wild) has_wildcard = has_wildcard || w;
          if (!has_wildcard) {
            // What it removes, if anything: forgetting what is not there did nothing.
            if (auto f = e.find(atom.predicate, atom.args); f && e.node(*f).premise) {
              record->actions.push_back({false, atom});
            }
            batch.retract_fact(std::move(atom));
            continue;
          }
          const std::vector<FactId>* candidates = e.bucket(
              action.predicate, action.index,
              action.index < 0 ? 0
                               : internal::EngineImpl::index_key(
                                     atom.args, e.pred(action.predicate)
                                                    .indexes[static_cast<std::size_t>(action.index)]
                                                    .mask));
          if (candidates == nullptr) continue;
          for (FactId f : *candidates) {
            if (!e.node(f).premise) continue;
            std::span<const Term> args = e.args(f);
            bool same = true;
            for (std::size_t i = 0; i < args.size() && same; ++i) {
              same = wild[i] || args[i] == atom.args[i];
            }
            if (same) {
              Atom found_atom{action.predicate, {args.begin(), args.end()}};
              record->actions.push_back({false, found_atom});
              batch.retract_fact(std::move(found_atom));
            }
          }
        }
        record->values = std::move(values);
        out.matches.push_back(std::move(record));
      });
      if (matched) break;
    }
  }
}

}  // namespace

ChangeSet internal::EngineImpl::run_change_updates(
    const ChangeSet& changes, std::size_t& staged, std::optional<double> time,
    std::vector<std::shared_ptr<const internal::UpdateMatch>>& matches) {
  if (changes.empty()) return {};
  // The predicates watched (few): a change of any other costs one comparison per watcher.
  std::vector<std::pair<PredicateId, UpdateRule::On>> watched;
  for (const internal::CompiledUpdate& u : updates_) {
    if (u.alive && u.source.on != UpdateRule::On::kEvent)
      watched.emplace_back(u.trigger, u.source.on);
  }
  if (watched.empty()) return {};
  Collected triggered;
  // In the order the change set lists the changes.
  for (const Change c : changes) {
    const UpdateRule::On on = c.in ? UpdateRule::On::kIn : UpdateRule::On::kOut;
    if (std::find(watched.begin(), watched.end(), std::make_pair(c.atom.predicate, on)) ==
        watched.end()) {
      continue;
    }
    collect_updates(*this, c.atom.to_atom(), on, {{}, time}, triggered);
  }
  matches.insert(matches.end(), triggered.matches.begin(), triggered.matches.end());
  if (triggered.batch.empty()) return {};
  // One more step of the same operation (no begin_operation: its garbage sweep could reclaim
  // facts the undo log still names). What it changes is not looked at again: no loops.
  staged = stage_batch(triggered.batch, staged);
  propagate();
  return finish_operation();
}

ChangeSet Engine::react(const ChangeSet& changes) {
  EngineImpl& e = impl();
  for (const Change c : changes) e.check_atom(c.atom.to_atom());
  for (const Change c : changes) e.claim_symbols(c.atom.args);
  e.premise_undo_.clear();
  return e.atomically(
      [&] {
        e.begin_operation();
        std::size_t staged = 0;
        std::vector<std::shared_ptr<const internal::UpdateMatch>> matches;
        ChangeSet step = e.run_change_updates(changes, staged, e.now_, matches);
        e.commit(staged, matches);
        return step;
      },
      [&] { e.undo_premises(); });
}

ChangeSet Engine::fire(const Atom& event, const Provenance& provenance) {
  EngineImpl& e = impl();
  e.check_atom(event);
  e.check_premise_predicate(event.predicate);
  e.claim_symbols(event.args);
  // The clock's change, checked before anything changes.
  Batch clock;
  const bool ticks = provenance.time.has_value() && !e.options_.clock.empty();
  if (ticks) {
    const double t = *provenance.time;
    if (!std::isfinite(t)) throw EngineError("an event's time must be a finite number");
    if (e.now_ && t < *e.now_) {
      throw EngineError("time goes backwards: an event at t=" + format_term(Term::real(t), {}) +
                        " after one at t=" + format_term(Term::real(*e.now_), {}));
    }
    const PredicateId p = e.predicate(e.options_.clock, 1);
    if (e.pred(p).functional_key != 0) {
      if (e.pred(p).functional_key > 0 || e.pred(p).premises > 0 || e.pred(p).deriving_rules > 0) {
        throw EngineError("the clock predicate '" + e.options_.clock +
                          "' is in use as something else (EngineOptions::clock)");
      }
      declare_functional(e.options_.clock, 1, 0);
    }
    e.check_premise_predicate(p);
    clock.assert_fact(Atom{p, {Term::real(t)}}, {"clock", t});
  }
  e.premise_undo_.clear();
  return e.atomically(
      [&] {
        // One operation: the event holds while the updates are matched, so rules can derive
        // from what it carries; then it goes and the updates' changes are made, and the
        // change set shows only what differs from before the event.
        e.begin_operation();
        const std::size_t clock_staged = e.stage_batch(clock);
        const FactId held = e.find_or_create(event.predicate, event.args);
        const bool standing = e.node(held).premise;  // asserted from outside as well
        if (!standing) e.change_premise(held, true);
        e.propagate();
        Collected collected;
        collect_updates(e, event, UpdateRule::On::kEvent, provenance, collected);
        if (!standing) e.change_premise(held, false);
        std::size_t staged = e.stage_batch(collected.batch, clock_staged);
        e.propagate();
        ChangeSet changes = e.finish_operation();
        e.add_change_updates(changes, staged, ticks ? provenance.time : e.now_, collected.matches);
        e.commit(staged, collected.matches);
        if (ticks) e.now_ = provenance.time;
        return changes;
      },
      [&] { e.undo_premises(); });
}

std::optional<double> Engine::now() const { return impl().now_; }

}  // namespace scenekb::engine
