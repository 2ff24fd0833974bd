// The truth-maintenance network as a Boost.Graph: facts and justifications with support edges.
#pragma once

#include <string>

// Boost 1.74's named_graph leaves a boost::optional uninitialised on a path GCC 12 cannot rule
// out, and at -O1 with sanitizers GCC reports it (-Wuninitialized) from inside Boost.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/adjacency_list.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "scenekb/engine/id.h"

namespace scenekb::engine {

struct DependencyVertex {
  enum class Kind { kFact, kJustification };
  Kind kind = Kind::kFact;
  FactId fact;                    // kFact
  JustificationId justification;  // kJustification
  bool in = false;                // kFact: IN; kJustification: valid
  bool premise = false;           // kFact
  bool supporting = false;        // kJustification: it is the head's current support
  std::string label;              // the atom, or the rule name
};

struct DependencyEdge {
  enum class Kind {
    kAntecedent,        // fact -> justification: the justification needs the fact IN
    kAbsentAntecedent,  // fact -> justification: the justification needs the fact OUT
    kSupports           // justification -> fact: the justification derives the fact
  };
  Kind kind = Kind::kAntecedent;
};

/// A snapshot of the network. Vertices are facts (IN, and OUT facts that some justification
/// mentions) and justifications; walk it with any Boost.Graph algorithm.
using DependencyGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS,
                                              DependencyVertex, DependencyEdge>;

/// Graphviz DOT: facts as ellipses (grey when OUT, bold when premises), justifications as boxes,
/// dashed edges for absent antecedents.
std::string to_dot(const DependencyGraph& graph);

}  // namespace scenekb::engine
