#include "tiling_consensus.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include <boost/pending/disjoint_sets.hpp>

namespace scenekb::perception::detail {

namespace {

using PiecePair = std::pair<int, int>;  // two piece ids, the smaller first

// The edges of one tiling's graph between two pieces, by kind.
struct Border {
  int joining = 0, parting = 0;
};

// The number of supervoxels `t` numbers, checking that each index is -1 (a point of none)
// or below `points`: a tiling has no more supervoxels than points.
int supervoxel_count(const Tiling& t, const char* which, std::size_t points) {
  auto refuse = [&](const std::string& what) {
    throw std::invalid_argument(std::string("reconcile_tilings: the ") + which + " tiling's " +
                                what + " is not below its " + std::to_string(points) + " points");
  };
  const auto limit = static_cast<long long>(points);
  long long count = 0;
  for (int s : t.supervoxel) {
    if (s < -1 || s >= limit) refuse("supervoxel " + std::to_string(s));
    count = std::max<long long>(count, s + 1LL);
  }
  for (const Tiling::Edge& e : t.edges) {
    if (e.a < 0 || e.b < 0 || e.a >= limit || e.b >= limit)
      refuse("edge " + std::to_string(e.a) + "-" + std::to_string(e.b));
    count = std::max({count, e.a + 1LL, e.b + 1LL});
  }
  return static_cast<int>(count);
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

}  // namespace

std::vector<int> reconcile_tilings(const Tiling& first, const Tiling& second,
                                   std::size_t least_piece) {
  const std::size_t n = first.part.size();
  if (first.supervoxel.size() != n || second.part.size() != n || second.supervoxel.size() != n)
    throw std::invalid_argument("reconcile_tilings: the tilings are not of the same points");
  const int first_count = supervoxel_count(first, "first", n);
  const int second_count = supervoxel_count(second, "second", n);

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
  // A small piece that is less than its part in either tiling is where the two disagree
  // along a border: its points are left to be placed. A small part both agree on stays.
  std::unordered_map<int, std::size_t> first_size, second_size;
  for (std::size_t i = 0; i < n; ++i)
    if (piece[i] >= 0) ++first_size[first.part[i]], ++second_size[second.part[i]];
  std::vector<char> disagreement(parts_of_piece.size(), 0);
  for (std::size_t p = 0; p < parts_of_piece.size(); ++p)
    disagreement[p] =
        piece_size[p] <= least_piece && (piece_size[p] < first_size.at(parts_of_piece[p].first) ||
                                         piece_size[p] < second_size.at(parts_of_piece[p].second));
  for (int& p : piece)
    if (p >= 0 && disagreement[static_cast<std::size_t>(p)] != 0) p = -1;

  const std::vector<int> majority[2] = {majority_label(first.supervoxel, piece, first_count),
                                        majority_label(second.supervoxel, piece, second_count)};
  // A piece that is no supervoxel's majority in either tiling (a strip between the two
  // tilings' borders) has no border of its own to be joined by: its points are left to be
  // placed too, with their supervoxels.
  std::vector<char> holds_a_supervoxel(parts_of_piece.size(), 0);
  for (const auto& of_tiling : majority)
    for (int p : of_tiling)
      if (p >= 0) holds_a_supervoxel[static_cast<std::size_t>(p)] = 1;
  for (int& p : piece)
    if (p >= 0 && holds_a_supervoxel[static_cast<std::size_t>(p)] == 0) p = -1;

  const std::map<PiecePair, Border> border[2] = {borders(first, majority[0]),
                                                 borders(second, majority[1])};
  boost::disjoint_sets_with_storage<> joined(parts_of_piece.size());
  for (const auto& of_tiling : border)
    for (const auto& [pair, unused] : of_tiling) {
      const auto& [x, y] = pair;
      const bool first_joins = parts_of_piece[static_cast<std::size_t>(x)].first ==
                               parts_of_piece[static_cast<std::size_t>(y)].first;
      const bool second_joins = parts_of_piece[static_cast<std::size_t>(x)].second ==
                                parts_of_piece[static_cast<std::size_t>(y)].second;
      if (!first_joins && !second_joins) continue;
      // They are not joined here when the tiling that joins them has more parting edges
      // than joining ones between them (a third piece joined to both still joins them).
      const auto& joining = border[first_joins ? 0 : 1];
      const auto found = joining.find(pair);
      if (found != joining.end() && found->second.parting > found->second.joining) continue;
      joined.union_set(static_cast<std::size_t>(x), static_cast<std::size_t>(y));
    }

  std::map<std::size_t, int> id_of_root;
  std::vector<int> out(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (piece[i] < 0) continue;
    const auto [it, added] = id_of_root.emplace(joined.find_set(static_cast<std::size_t>(piece[i])),
                                                static_cast<int>(id_of_root.size()));
    out[i] = it->second;
  }
  return out;
}

void place_by_supervoxel(std::vector<int>& part, const std::vector<int>& supervoxel) {
  if (supervoxel.size() != part.size())
    throw std::invalid_argument("place_by_supervoxel: a supervoxel per point is needed");
  int count = 0;
  for (int s : supervoxel) {
    if (s < -1 || static_cast<long long>(s) >= static_cast<long long>(part.size()))
      throw std::invalid_argument("place_by_supervoxel: supervoxel " + std::to_string(s) +
                                  " is not below the " + std::to_string(part.size()) + " points");
    count = std::max(count, s + 1);
  }
  const std::vector<int> majority = majority_label(supervoxel, part, count);
  for (std::size_t i = 0; i < part.size(); ++i)
    if (part[i] < 0 && supervoxel[i] >= 0)
      part[i] = majority[static_cast<std::size_t>(supervoxel[i])];
}

}  // namespace scenekb::perception::detail
