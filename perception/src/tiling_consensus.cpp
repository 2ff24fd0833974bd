#include "tiling_consensus.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace scenekb::perception::detail {

namespace {

using PiecePair = std::pair<int, int>;  // two piece ids, the smaller first

// The edges of one tiling's graph between two pieces, by kind.
struct Border {
  int joining = 0, parting = 0;
};

int supervoxel_count(const Tiling& t, const char* which) {
  int count = 0;
  for (int s : t.supervoxel) {
    if (s < -1)
      throw std::invalid_argument(std::string(which) + " tiling: supervoxel index " +
                                  std::to_string(s) + " below -1");
    count = std::max(count, s + 1);
  }
  for (const Tiling::Edge& e : t.edges) {
    if (e.a < 0 || e.b < 0)
      throw std::invalid_argument(std::string(which) + " tiling: edge " + std::to_string(e.a) +
                                  "-" + std::to_string(e.b) + " has a negative end");
    count = std::max({count, e.a + 1, e.b + 1});
  }
  return count;
}

// For each supervoxel, the label most of its points have (the smaller on a tie), or -1 if
// none of its points has one. A supervoxel's points mostly share one or two labels, so each
// keeps a short list of counts.
std::vector<int> majority_label(const std::vector<int>& supervoxel, const std::vector<int>& label,
                                int count) {
  std::vector<std::vector<std::pair<int, std::size_t>>> tally(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (supervoxel[i] < 0 || label[i] < 0) continue;
    auto& counts = tally[static_cast<std::size_t>(supervoxel[i])];
    const auto it = std::find_if(counts.begin(), counts.end(),
                                 [&](const auto& c) { return c.first == label[i]; });
    if (it == counts.end())
      counts.emplace_back(label[i], 1);
    else
      ++it->second;
  }
  std::vector<int> majority(static_cast<std::size_t>(count), -1);
  for (std::size_t s = 0; s < tally.size(); ++s) {
    std::size_t best = 0;
    for (const auto& [l, n] : tally[s])
      if (n > best || (n == best && l < majority[s])) {
        best = n;
        majority[s] = l;
      }
  }
  return majority;
}

std::map<PiecePair, Border> borders(const Tiling& t, const std::vector<int>& supervoxel_piece) {
  std::map<PiecePair, Border> out;
  for (const Tiling::Edge& e : t.edges) {
    const int x = supervoxel_piece[static_cast<std::size_t>(e.a)];
    const int y = supervoxel_piece[static_cast<std::size_t>(e.b)];
    if (x < 0 || y < 0 || x == y) continue;
    Border& b = out[std::minmax(x, y)];
    b.joining += e.joins ? 1 : 0;
    b.parting += e.parts ? 1 : 0;
  }
  return out;
}

int root(std::vector<int>& parent, int v) {
  while (parent[static_cast<std::size_t>(v)] != v) {
    int& up = parent[static_cast<std::size_t>(v)];
    up = parent[static_cast<std::size_t>(up)];  // path halving
    v = up;
  }
  return v;
}

}  // namespace

std::vector<int> reconcile_tilings(const Tiling& first, const Tiling& second,
                                   std::size_t least_piece) {
  const std::size_t n = first.part.size();
  if (first.supervoxel.size() != n || second.part.size() != n || second.supervoxel.size() != n)
    throw std::invalid_argument("reconcile_tilings: the tilings are not of the same points");
  const int first_count = supervoxel_count(first, "first");
  const int second_count = supervoxel_count(second, "second");

  // The pieces: points in the same part in both tilings.
  std::unordered_map<std::uint64_t, int> piece_id;
  std::vector<std::pair<int, int>> parts_of_piece;
  std::vector<std::size_t> piece_size;
  std::vector<int> piece(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (first.part[i] < 0 || second.part[i] < 0) continue;
    const std::pair<int, int> parts{first.part[i], second.part[i]};
    const std::uint64_t key =
        (static_cast<std::uint64_t>(parts.first) << 32U) | static_cast<std::uint32_t>(parts.second);
    const auto [it, added] = piece_id.emplace(key, static_cast<int>(parts_of_piece.size()));
    if (added) {
      parts_of_piece.push_back(parts);
      piece_size.push_back(0);
    }
    piece[i] = it->second;
    ++piece_size[static_cast<std::size_t>(it->second)];
  }
  for (int& p : piece)
    if (p >= 0 && piece_size[static_cast<std::size_t>(p)] <= least_piece) p = -1;

  const std::map<PiecePair, Border> border[2] = {
      borders(first, majority_label(first.supervoxel, piece, first_count)),
      borders(second, majority_label(second.supervoxel, piece, second_count))};
  std::vector<int> parent(parts_of_piece.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& of_tiling : border)
    for (const auto& [pair, unused] : of_tiling) {
      const auto& [x, y] = pair;
      const bool first_joins = parts_of_piece[static_cast<std::size_t>(x)].first ==
                               parts_of_piece[static_cast<std::size_t>(y)].first;
      const bool second_joins = parts_of_piece[static_cast<std::size_t>(x)].second ==
                                parts_of_piece[static_cast<std::size_t>(y)].second;
      if (!first_joins && !second_joins) continue;
      // They stay parted when the tiling that joins them has more parting edges than
      // joining ones between them.
      const auto& joining = border[first_joins ? 0 : 1];
      const auto found = joining.find(pair);
      if (found != joining.end() && found->second.parting > found->second.joining) continue;
      parent[static_cast<std::size_t>(root(parent, x))] = root(parent, y);
    }

  std::map<int, int> id_of_root;
  std::vector<int> out(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (piece[i] < 0) continue;
    const auto [it, added] =
        id_of_root.emplace(root(parent, piece[i]), static_cast<int>(id_of_root.size()));
    out[i] = it->second;
  }
  return out;
}

void place_by_supervoxel(std::vector<int>& part, const std::vector<int>& supervoxel) {
  if (supervoxel.size() != part.size())
    throw std::invalid_argument("place_by_supervoxel: a supervoxel per point is needed");
  int count = 0;
  for (int s : supervoxel) count = std::max(count, s + 1);
  const std::vector<int> majority = majority_label(supervoxel, part, count);
  for (std::size_t i = 0; i < part.size(); ++i)
    if (part[i] < 0 && supervoxel[i] >= 0)
      part[i] = majority[static_cast<std::size_t>(supervoxel[i])];
}

}  // namespace scenekb::perception::detail
