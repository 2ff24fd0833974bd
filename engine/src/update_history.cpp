// Update records as text, and the bounded history per symbol.
#include "update_history.h"

#include "engine_impl.h"
#include "scenekb/engine/errors.h"
#include "scenekb/engine/syntax.h"
#include "text.h"

namespace scenekb::engine {

std::string UpdateRecord::heading() const {
  std::string s = "update " + update;
  if (alternative > 0) s += ", else " + std::to_string(alternative);
  if (location.known()) s += " (at " + location.to_string() + ")";
  s += " on " + event;
  if (!event_source.empty()) s += " from " + escape_controls(event_source);
  if (time) s += " at t=" + format_term(Term::real(*time), SymbolTable{});
  return s;
}

std::string UpdateRecord::to_string() const {
  std::string s = heading() + "\n";
  if (!trigger_held.empty()) s += "  when " + trigger_held + "\n";
  if (!bindings.empty()) s += "  with " + internal::bindings_joined(bindings) + "\n";
  for (const std::string& c : conditions) s += "  saw " + c + "\n";
  for (const std::string& a : actions) s += "  did " + a + "\n";
  return s;
}

namespace internal {

FiredEvent::Held held_now(const EngineImpl& engine, FactId fact) {
  FiredEvent::Held held;
  const Node& n = engine.node(fact);
  if (n.support == kPremiseSupport) {
    held.premise = true;
    if (const Provenance* p = engine.provenance_of(fact)) {
      held.source = p->update ? describe(*p->update, engine).heading() : p->source;
    }
    return held;
  }
  const Justification& j = engine.just(n.support);
  const CompiledRule& rule = engine.rules()[j.rule.value()];
  held.rule = rule.auxiliary && rule.parent.valid()
                  ? engine.rules()[rule.parent.value()].source.name
                  : rule.source.name;
  held.location = rule.source.location;
  for (FactId f : engine.in_list(j)) {
    const Node& premise = engine.node(f);
    if (engine.pred(premise.predicate).internal) continue;  // the engine's own facts
    const auto args = engine.args(f);
    held.from.push_back({premise.predicate, {args.begin(), args.end()}});
  }
  return held;
}

UpdateRecord describe(const UpdateMatch& match, const EngineImpl& engine) {
  const AlternativeInfo& alt = *match.alternative;
  const SymbolTable& symbols = engine.symbols_;
  UpdateRecord out;
  out.update = alt.update;
  out.alternative = alt.alternative;
  out.location = alt.location;
  const char* change = match.event->on == UpdateRule::On::kIn    ? "+"
                       : match.event->on == UpdateRule::On::kOut ? "-"
                                                                 : "";
  out.event = change + engine.format(match.event->event.predicate, match.event->event.args);
  out.event_source = match.event->source;
  out.time = match.event->time;
  if (const auto& held = match.event->held) {
    const std::string fact = engine.format(match.event->event.predicate, match.event->event.args);
    if (held->premise) {
      out.trigger_held = fact + " held as a premise" +
                         (held->source.empty() ? "" : " from " + escape_controls(held->source));
    } else {
      out.trigger_held = fact + " held by rule " + held->rule;
      if (held->location.known()) out.trigger_held += " (" + held->location.to_string() + ")";
      std::string from;
      for (const Atom& a : held->from) {
        from += (from.empty() ? "" : ", ") + engine.format(a.predicate, a.args);
      }
      if (!from.empty()) out.trigger_held += " from " + from;
    }
  }
  out.bindings = bindings_text(alt.slots, match.values, alt.bound, symbols);
  // Which of them the event gave (its values are in the event's text too).
  std::vector<char> event_only(alt.bound.size(), 0);
  for (std::size_t i = 0; i < event_only.size() && i < alt.from_event.size(); ++i) {
    event_only[i] = alt.bound[i] != 0 && alt.from_event[i] != 0 ? 1 : 0;
  }
  for (const Binding& b : bindings_text(alt.slots, match.values, event_only, symbols)) {
    out.from_event.push_back(b.first);
  }
  // The rule compiler's own variables (`confidence(?o) += 10` reads the old value into one)
  // are not the author's: their values show in the conditions.
  std::erase_if(out.bindings, [](const Binding& b) { return b.first.starts_with("?__"); });
  for (std::size_t i = 0; i < alt.conditions.size(); ++i) {
    const Literal& l = alt.conditions[i];
    switch (l.kind) {
      case Literal::Kind::kPositive:
        out.conditions.push_back(
            render_pattern(l.pattern, alt.slots, match.values, alt.bound, symbols));
        break;
      case Literal::Kind::kNegated:
        out.conditions.push_back(
            "not " + render_pattern(l.pattern, alt.slots, match.values, alt.bound, symbols));
        break;
      case Literal::Kind::kTest: {
        // With its operands' values: `?c > 10: 15 > 10`.
        std::string text = literal_text(l);
        for (const TestTrace& t : alt.tests) {
          if (t.literal != i) continue;
          std::vector<std::string> operands;
          for (const Program& p : t.operands) {
            Term v;
            std::string error;
            operands.push_back(p.evaluate(match.values.data(), v, &error) ? format_term(v, symbols)
                                                                          : "error: " + error);
          }
          if (!operands.empty()) text += ": " + evaluated_text(l.expr, operands);
        }
        out.conditions.push_back(std::move(text));
        break;
      }
      default:  // lets: their variables' values are in the bindings
        out.conditions.push_back(literal_text(l));
        break;
    }
  }
  for (const std::string& c : match.composed) out.conditions.push_back(c);
  for (const UpdateMatch::Action& a : match.actions) {
    out.actions.push_back((a.asserted ? "+" : "-") + engine.format(a.atom.predicate, a.atom.args));
  }
  return out;
}

template <typename F>
void UpdateHistory::for_each_subject(const UpdateMatch& match, F&& f) {
  // Few actions per match: a linear check for repeats beats a set.
  for (std::size_t i = 0; i < match.actions.size(); ++i) {
    const std::vector<Term>& args = match.actions[i].atom.args;
    if (args.empty() || !args[0].is_symbol()) continue;
    bool repeated = false;
    for (std::size_t j = 0; j < i && !repeated; ++j) {
      const std::vector<Term>& earlier = match.actions[j].atom.args;
      repeated = !earlier.empty() && earlier[0] == args[0];
    }
    if (!repeated) f(args[0].as_symbol().value());
  }
}

void UpdateHistory::reserve(const std::vector<std::shared_ptr<const UpdateMatch>>& matches) {
  to_evict_.clear();
  if (length_ == 0 || symbols_ == 0 || matches.empty()) return;
  // How many records each symbol gets in this operation (several matches may name one).
  std::unordered_map<std::uint32_t, std::size_t> coming;
  for (const auto& match : matches) {
    for_each_subject(*match, [&](std::uint32_t symbol) { ++coming[symbol]; });
  }
  std::size_t fresh = 0;
  for (const auto& [symbol, n] : coming) {
    auto [it, inserted] = rings_.try_emplace(symbol);
    if (inserted) {
      ++fresh;
      try {
        it->second.in_order = written_.insert(written_.end(), symbol);
      } catch (...) {
        rings_.erase(it);
        throw;
      }
    }
    std::vector<std::shared_ptr<const UpdateMatch>>& slots = it->second.slots;
    const std::size_t needed = std::min(length_, slots.size() + n);
    if (needed > slots.capacity()) {
      slots.reserve(std::min(length_, std::max(needed, slots.capacity() * 2)));
    }
  }
  // Past the bound, the rings written longest ago (none that this operation writes) go.
  if (rings_.size() > symbols_) {
    const std::size_t excess = rings_.size() - symbols_;
    to_evict_.reserve(std::min(excess, fresh));
    for (auto it = written_.begin(); it != written_.end() && to_evict_.size() < excess; ++it)
      if (coming.count(*it) == 0) to_evict_.push_back(*it);
  }
}

void UpdateHistory::record(
    const std::vector<std::shared_ptr<const UpdateMatch>>& matches) noexcept {
  for (std::uint32_t symbol : to_evict_) {
    auto it = rings_.find(symbol);
    if (it == rings_.end()) continue;
    written_.erase(it->second.in_order);
    rings_.erase(it);
  }
  to_evict_.clear();
  if (length_ == 0 || symbols_ == 0) return;
  for (const auto& match : matches) {
    for_each_subject(*match, [&](std::uint32_t symbol) {
      auto it = rings_.find(symbol);
      // reserve() made every ring and its room: a miss is a bug, and record() is noexcept,
      // so the demand ends the program, loudly.
      SCENEKB_DEMAND(it != rings_.end(), "an update's history was recorded without its ring");
      Ring& ring = it->second;
      written_.splice(written_.end(), written_, ring.in_order);  // now the latest written
      if (ring.slots.size() < length_) {
        SCENEKB_DEMAND(ring.slots.size() < ring.slots.capacity(),
                       "an update's history was recorded without room in its ring");
        ring.slots.push_back(match);  // within the reserved capacity: does not allocate
        return;
      }
      ring.slots[ring.next] = match;
      ring.next = (ring.next + 1) % length_;
    });
  }
}

std::size_t UpdateHistory::records() const {
  std::size_t n = 0;
  for (const auto& [symbol, ring] : rings_) n += ring.slots.size();
  return n;
}

std::vector<std::shared_ptr<const UpdateMatch>> UpdateHistory::of(SymbolId symbol) const {
  std::vector<std::shared_ptr<const UpdateMatch>> out;
  auto it = rings_.find(symbol.value());
  if (it == rings_.end()) return out;
  const Ring& ring = it->second;
  const std::size_t n = ring.slots.size();
  // Until full, in order; once full, from the oldest (the next to overwrite).
  for (std::size_t i = 0; i < n; ++i) out.push_back(ring.slots[(ring.next + i) % n]);
  return out;
}

}  // namespace internal

std::vector<UpdateRecord> Engine::history(std::string_view symbol) const {
  const internal::EngineImpl& e = impl();
  const SymbolId id = e.symbols_.find(symbol);
  std::vector<UpdateRecord> out;
  if (!id.valid()) return out;
  for (const auto& match : e.history_.of(id)) out.push_back(internal::describe(*match, e));
  return out;
}

}  // namespace scenekb::engine
