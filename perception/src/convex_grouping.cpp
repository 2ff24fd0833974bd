#include "convex_grouping.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace scenekb::perception::detail {

namespace {

// Parts renumbered 1..k in the order of their lowest supervoxel.
void renumber(std::vector<int>& part) {
  std::map<int, int> number;
  for (int& p : part) {
    const auto [at, fresh] = number.emplace(p, static_cast<int>(number.size()) + 1);
    p = at->second;
  }
}

}  // namespace

std::vector<int> group_convex(std::size_t supervoxels, const std::vector<Tiling::Edge>& edges,
                              std::size_t min_part_size) {
  for (const Tiling::Edge& e : edges)
    if (e.a < 0 || e.b < 0 || static_cast<std::size_t>(e.a) >= supervoxels ||
        static_cast<std::size_t>(e.b) >= supervoxels)
      throw std::invalid_argument("group_convex: an edge joins supervoxel " + std::to_string(e.a) +
                                  " and " + std::to_string(e.b) + " of " +
                                  std::to_string(supervoxels));
  // Joining neighbours of each supervoxel; components grown from the lowest unvisited one,
  // with an explicit stack.
  std::vector<std::vector<int>> joined(supervoxels);
  for (const Tiling::Edge& e : edges)
    if (e.joins && e.a != e.b) {
      joined[static_cast<std::size_t>(e.a)].push_back(e.b);
      joined[static_cast<std::size_t>(e.b)].push_back(e.a);
    }
  std::vector<int> part(supervoxels, 0);
  int parts = 0;
  std::vector<int> stack;
  for (std::size_t seed = 0; seed < supervoxels; ++seed) {
    if (part[seed] != 0) continue;
    part[seed] = ++parts;
    stack.assign(1, static_cast<int>(seed));
    while (!stack.empty()) {
      const auto v = static_cast<std::size_t>(stack.back());
      stack.pop_back();
      for (int n : joined[v])
        if (part[static_cast<std::size_t>(n)] == 0) {
          part[static_cast<std::size_t>(n)] = parts;
          stack.push_back(n);
        }
    }
  }

  if (min_part_size == 0) return part;
  for (bool merged = true; merged;) {
    merged = false;
    std::map<int, std::size_t> size;
    for (int p : part) ++size[p];
    std::map<int, std::set<int>> neighbours;
    for (const Tiling::Edge& e : edges) {
      const int a = part[static_cast<std::size_t>(e.a)], b = part[static_cast<std::size_t>(e.b)];
      if (a != b) neighbours[a].insert(b), neighbours[b].insert(a);
    }
    std::map<int, int> into;  // this pass's merges: small part -> the part it joins
    for (const auto& [p, n] : size) {
      if (n > min_part_size) continue;
      int best = 0;
      std::size_t best_size = n;
      for (int q : neighbours[p])  // in increasing order: ties keep the lowest
        if (size[q] > best_size || (best == 0 && size[q] == best_size))
          best = q, best_size = size[q];
      if (best == 0 || into.count(best) != 0) continue;
      into[p] = best;
      size[best] += n;
      merged = true;
    }
    // A part that took in another may have joined a third after: follow the chain (it
    // has no cycle, since no part joins one already merged away).
    for (int& p : part)
      for (auto found = into.find(p); found != into.end(); found = into.find(p)) p = found->second;
  }
  renumber(part);
  return part;
}

}  // namespace scenekb::perception::detail
