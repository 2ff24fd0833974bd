// A Boost.Graph snapshot of the truth-maintenance network, and its Graphviz rendering.
#include "scenekb/engine/dependency_graph.h"

#include <sstream>
#include <unordered_map>

#include <boost/graph/graphviz.hpp>

#include "engine_impl.h"
#include "store_inline.h"

namespace scenekb::engine {

using internal::EngineImpl;
using internal::Label;

DependencyGraph Engine::dependency_graph() const {
  const EngineImpl& e = impl();
  DependencyGraph g;
  std::unordered_map<FactId, DependencyGraph::vertex_descriptor> fact_vertex;
  auto vertex_of = [&](FactId f) {
    auto it = fact_vertex.find(f);
    if (it != fact_vertex.end()) return it->second;
    const internal::Node& n = e.node(f);
    DependencyVertex v;
    v.kind = DependencyVertex::Kind::kFact;
    v.fact = f;
    v.in = n.label == Label::kIn;
    v.premise = n.premise;
    v.label = e.format(n.predicate, e.args(f));
    auto d = boost::add_vertex(v, g);
    fact_vertex.emplace(f, d);
    return d;
  };
  // Every IN fact, then every justification with the facts it mentions.
  for (const internal::PredicateData& p : e.predicates_) {
    for (FactId f : p.in_facts) vertex_of(f);
  }
  for (std::size_t i = 0; i < e.nodes_size(); ++i) {
    const FactId f(static_cast<FactId::Underlying>(i));
    if (!e.node(f).alive) continue;
    {
      for (JustificationId j : e.node(f).justifications) {
        const internal::Justification& just = e.just(j);
        DependencyVertex v;
        v.kind = DependencyVertex::Kind::kJustification;
        v.justification = j;
        v.in = e.justification_valid(j);
        v.supporting = e.node(f).support == j;
        const internal::CompiledRule& rule = e.rules()[just.rule.value()];
        v.label = rule.source.name;
        auto jd = boost::add_vertex(v, g);
        for (FactId a : e.in_list(just)) {
          boost::add_edge(vertex_of(a), jd, DependencyEdge{DependencyEdge::Kind::kAntecedent}, g);
        }
        for (FactId a : e.out_list(just)) {
          boost::add_edge(vertex_of(a), jd, DependencyEdge{DependencyEdge::Kind::kAbsentAntecedent},
                          g);
        }
        boost::add_edge(jd, vertex_of(f), DependencyEdge{DependencyEdge::Kind::kSupports}, g);
      }
    }
  }
  return g;
}

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string to_dot(const DependencyGraph& graph) {
  std::ostringstream os;
  auto vertex_writer = [&](std::ostream& out, DependencyGraph::vertex_descriptor v) {
    const DependencyVertex& d = graph[v];
    out << "[label=\"" << escape(d.label) << "\"";
    if (d.kind == DependencyVertex::Kind::kFact) {
      out << ", shape=ellipse";
      if (d.premise) out << ", style=bold";
      if (!d.in) out << ", color=gray, fontcolor=gray";
    } else {
      out << ", shape=box, fontsize=10";
      if (!d.in) out << ", color=gray, fontcolor=gray";
      if (d.supporting) out << ", penwidth=2";
    }
    out << "]";
  };
  auto edge_writer = [&](std::ostream& out, DependencyGraph::edge_descriptor e) {
    switch (graph[e].kind) {
      case DependencyEdge::Kind::kAntecedent:
        out << "[arrowhead=none]";
        break;
      case DependencyEdge::Kind::kAbsentAntecedent:
        out << "[style=dashed, arrowhead=odot, label=\"not\"]";
        break;
      case DependencyEdge::Kind::kSupports:
        break;
    }
  };
  auto graph_writer = [](std::ostream& out) { out << "rankdir=BT;\n"; };
  boost::write_graphviz(os, graph, vertex_writer, edge_writer, graph_writer);
  return os.str();
}

}  // namespace scenekb::engine
