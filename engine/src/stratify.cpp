// Stratification: predicates are ordered so that every negated predicate is fully computed
// before any rule that negates it. A rule set that recurses through negation has no such order
// and is rejected, naming the predicates on the cycle.
#include <algorithm>
#include <deque>
#include <set>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>

#include "engine_impl.h"

namespace scenekb::engine::internal {

namespace {

struct Dependency {
  std::size_t from;  // body predicate
  std::size_t to;    // head predicate
  bool negated;
  RuleId rule;
};

// Shortest path from `from` to `to` inside one strongly connected component (breadth-first
// over the adjacency lists: linear in the graph, so even a huge rule set reports quickly).
std::vector<std::size_t> path_within(const std::vector<std::vector<std::size_t>>& successors,
                                     const std::vector<int>& component, std::size_t from,
                                     std::size_t to) {
  std::vector<long> parent(component.size(), -1);
  std::deque<std::size_t> queue{from};
  parent[from] = static_cast<long>(from);
  while (!queue.empty()) {
    std::size_t v = queue.front();
    queue.pop_front();
    if (v == to) break;
    for (std::size_t w : successors[v]) {
      if (component[w] == component[from] && parent[w] < 0) {
        parent[w] = static_cast<long>(v);
        queue.push_back(w);
      }
    }
  }
  std::vector<std::size_t> path;
  for (std::size_t v = to; v != from; v = static_cast<std::size_t>(parent[v])) path.push_back(v);
  path.push_back(from);
  std::reverse(path.begin(), path.end());
  return path;
}

template <class F>
void for_each_dependency(const CompiledRule& r, F f) {
  for (PredicateId p : r.positive) f(p, false);
  // The full plan holds the rewritten negations (auxiliary predicates where needed).
  for (const Step& s : r.full_plan.steps) {
    if (s.kind == Step::Kind::kNegation) f(s.predicate, true);
  }
}

}  // namespace

bool EngineImpl::strata_admit(std::size_t first) {
  // Every existing dependency satisfies stratum(body) + negated <= stratum(head). If the new
  // ones do too, the strata stand, and no cycle through negation can have formed: along any
  // path strata never decrease, so a cycle has one stratum throughout, and a negated edge
  // would need a higher one.
  //
  // A new rule's head that nothing reads yet and only new rules derive (the next link of a
  // chain, the auxiliary predicate of a negation) may simply be raised to what its rule needs:
  // raising a predicate breaks only dependencies out of it, and it has none. Rules added in
  // dependency order thus never restratify; anything else falls back to stratify().
  std::vector<std::pair<PredicateId, int>> raised;
  std::set<std::uint32_t> read_earlier;  // predicates read by the new rules seen so far
  auto required = [&](const CompiledRule& r) {
    int need = 0;
    for_each_dependency(r, [&](PredicateId p, bool negated) {
      need = std::max(need, pred(p).stratum + (negated ? 1 : 0));
    });
    return need;
  };
  bool ok = true;
  for (std::size_t i = first; i < rules_.size() && ok; ++i) {
    const CompiledRule& r = rules_[i];
    const int need = required(r);
    PredicateData& head = pred(r.head);
    if (need > head.stratum) {
      const bool free = head.triggers.empty() && head.negated_by == 0 && head.deriving_rules == 0 &&
                        read_earlier.count(r.head.value()) == 0;
      if (!free) {
        ok = false;
        break;
      }
      raised.emplace_back(r.head, head.stratum);
      head.stratum = need;
    }
    for_each_dependency(r, [&](PredicateId p, bool) { read_earlier.insert(p.value()); });
  }
  // A rule that reads its own head (through negation, say) is still unsatisfied: re-check.
  for (std::size_t i = first; i < rules_.size() && ok; ++i) {
    ok = required(rules_[i]) <= pred(rules_[i].head).stratum;
  }
  if (ok) {
    int top = 0;
    for (auto [p, old] : raised) top = std::max(top, pred(p).stratum);
    try {
      ensure_strata(top);
    } catch (...) {
      ok = false;
    }
  }
  if (!ok) {
    for (auto it = raised.rbegin(); it != raised.rend(); ++it) pred(it->first).stratum = it->second;
  }
  return ok;
}

void EngineImpl::stratify() {
  const std::size_t n = predicates_.size();
  std::vector<Dependency> deps;
  for (const CompiledRule& r : rules_) {
    if (!r.alive) continue;
    for_each_dependency(r, [&](PredicateId p, bool negated) {
      deps.push_back({p.value(), r.head.value(), negated, r.id});
    });
  }
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  Graph g(n);
  for (const Dependency& d : deps) boost::add_edge(d.from, d.to, g);
  std::vector<int> component(n);
  const int components =
      n == 0
          ? 0
          : boost::strong_components(g, boost::make_iterator_property_map(
                                            component.begin(), boost::get(boost::vertex_index, g)));
  for (const Dependency& d : deps) {
    if (!d.negated || component[d.from] != component[d.to]) continue;
    // d.to depends negatively on d.from, and d.from depends on d.to: name the loop
    // d.from -> ... -> d.to -> d.from (read: each predicate is used to derive the next).
    std::vector<std::vector<std::size_t>> successors(n);
    for (const Dependency& e : deps) successors[e.from].push_back(e.to);
    std::vector<std::size_t> path = path_within(successors, component, d.to, d.from);
    std::vector<std::string> names;
    names.push_back(predicates_[d.from].name);
    for (std::size_t v : path) names.push_back(predicates_[v].name);
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i) text += (i ? " -> " : "") + names[i];
    const CompiledRule& rule = rules_[d.rule.value()];
    const CompiledRule& shown = rule.auxiliary ? rules_[rule.parent.value()] : rule;
    throw StratificationError("recursion through negation: " + text + " (rule '" +
                                  shown.source.name + "' negates " + predicates_[d.from].name + ")",
                              names, shown.source.location);
  }
  // Strata: the longest path over the component DAG, negative edges counting one, in
  // topological order (Kahn's algorithm): linear in the rules, however they are ordered.
  const auto c = static_cast<std::size_t>(components);
  std::vector<std::vector<std::pair<std::size_t, int>>> out(c);
  std::vector<std::size_t> indegree(c, 0);
  for (const Dependency& d : deps) {
    const auto from = static_cast<std::size_t>(component[d.from]);
    const auto to = static_cast<std::size_t>(component[d.to]);
    if (from == to) continue;
    out[from].emplace_back(to, d.negated ? 1 : 0);
    ++indegree[to];
  }
  std::vector<int> component_stratum(c, 0);
  std::vector<std::size_t> ready;
  for (std::size_t i = 0; i < c; ++i) {
    if (indegree[i] == 0) ready.push_back(i);
  }
  while (!ready.empty()) {
    const std::size_t v = ready.back();
    ready.pop_back();
    for (auto [w, weight] : out[v]) {
      component_stratum[w] = std::max(component_stratum[w], component_stratum[v] + weight);
      if (--indegree[w] == 0) ready.push_back(w);
    }
  }
  int max_stratum = 0;
  for (std::size_t p = 0; p < n; ++p) {
    max_stratum = std::max(max_stratum, component_stratum[static_cast<std::size_t>(component[p])]);
  }
  ensure_strata(max_stratum);  // may throw: before any stratum changes
  for (std::size_t p = 0; p < n; ++p) {
    predicates_[p].stratum = component_stratum[static_cast<std::size_t>(component[p])];
  }
}

void EngineImpl::update_trigger_strata(std::span<const PredicateId> only) {
  auto update = [&](PredicateData& p) {
    p.trigger_strata.clear();
    for (const Trigger& t : p.triggers) {
      p.trigger_strata.push_back(predicates_[rules_[t.rule.value()].head.value()].stratum);
    }
    std::sort(p.trigger_strata.begin(), p.trigger_strata.end());
    p.trigger_strata.erase(std::unique(p.trigger_strata.begin(), p.trigger_strata.end()),
                           p.trigger_strata.end());
  };
  if (only.empty()) {
    for (PredicateData& p : predicates_) update(p);
    return;
  }
  for (PredicateId p : only) update(pred(p));
}

}  // namespace scenekb::engine::internal
