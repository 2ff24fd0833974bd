// Stratification: predicates are ordered so that every negated predicate is fully computed
// before any rule that negates it. A rule set that recurses through negation has no such order
// and is rejected, naming the predicates on the cycle.
#include <algorithm>
#include <deque>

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

// Shortest path from `from` to `to` inside one strongly connected component.
std::vector<std::size_t> path_within(const std::vector<Dependency>& deps,
                                     const std::vector<int>& component, std::size_t from,
                                     std::size_t to) {
  std::vector<long> parent(component.size(), -1);
  std::deque<std::size_t> queue{from};
  parent[from] = static_cast<long>(from);
  while (!queue.empty()) {
    std::size_t v = queue.front();
    queue.pop_front();
    if (v == to) break;
    for (const Dependency& d : deps) {
      if (d.from == v && component[d.to] == component[from] && parent[d.to] < 0) {
        parent[d.to] = static_cast<long>(v);
        queue.push_back(d.to);
      }
    }
  }
  std::vector<std::size_t> path;
  for (std::size_t v = to; v != from; v = static_cast<std::size_t>(parent[v])) path.push_back(v);
  path.push_back(from);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace

void EngineImpl::stratify() {
  const std::size_t n = predicates_.size();
  std::vector<Dependency> deps;
  for (const CompiledRule& r : rules_) {
    if (!r.alive) continue;
    for (PredicateId p : r.positive) deps.push_back({p.value(), r.head.value(), false, r.id});
    // The full plan holds the rewritten negations (auxiliary predicates where needed).
    for (const Step& s : r.full_plan.steps) {
      if (s.kind == Step::Kind::kNegation) {
        deps.push_back({s.predicate.value(), r.head.value(), true, r.id});
      }
    }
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
    std::vector<std::size_t> path = path_within(deps, component, d.to, d.from);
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
  // Strata: longest path over the component DAG, negative edges counting one.
  std::vector<int> component_stratum(static_cast<std::size_t>(components), 0);
  bool changed = true;
  // Bellman-Ford style relaxation; the component graph is acyclic so this terminates within
  // `components` rounds. Rule sets are small, and this runs only when rules change.
  for (int round = 0; changed && round <= components; ++round) {
    changed = false;
    for (const Dependency& d : deps) {
      auto from = static_cast<std::size_t>(component[d.from]);
      auto to = static_cast<std::size_t>(component[d.to]);
      int want = component_stratum[from] + (d.negated ? 1 : 0);
      if (from != to && component_stratum[to] < want) {
        component_stratum[to] = want;
        changed = true;
      }
    }
  }
  for (std::size_t p = 0; p < n; ++p) {
    predicates_[p].stratum = component_stratum[static_cast<std::size_t>(component[p])];
  }
  for (PredicateData& p : predicates_) {
    p.trigger_strata.clear();
    for (const Trigger& t : p.triggers) {
      p.trigger_strata.push_back(predicates_[rules_[t.rule.value()].head.value()].stratum);
    }
    std::sort(p.trigger_strata.begin(), p.trigger_strata.end());
    p.trigger_strata.erase(std::unique(p.trigger_strata.begin(), p.trigger_strata.end()),
                           p.trigger_strata.end());
  }
  int max_stratum = 0;
  for (const PredicateData& p : predicates_) max_stratum = std::max(max_stratum, p.stratum);
  ensure_strata(max_stratum);
}

}  // namespace scenekb::engine::internal
