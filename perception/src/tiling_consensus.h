// Reconciling the convex split of one cluster over two tilings of supervoxels. Plain C++ (no
// PCL), internal to perception/.
#pragma once

#include <cstddef>
#include <vector>

namespace scenekb::perception::detail {

/// One tiling's convex split of a cluster's points.
struct Tiling {
  std::vector<int> supervoxel;  ///< per point: its supervoxel, 0..n-1, or -1 for none
  std::vector<int> part;        ///< per point: its convex part, or -1 for none
  struct Edge {
    int a = 0, b = 0;    ///< two adjacent supervoxels
    bool joins = false;  ///< the grouping may join them (convex, no colour edge)
    /// Evidence of two objects: the surfaces meet at a concave angle, or their hues differ
    /// as much as the colour cut asks.
    bool parts = false;
  };
  std::vector<Edge> edges;  ///< the supervoxel adjacency graph
};

/// The parts of a cluster's points from two tilings of them: a part per point, 0..k-1, or -1
/// for a point the caller must place: one of no part in either tiling, or of a piece where
/// the tilings disagree (below).
///
/// The pieces are the points that the two tilings put in the same parts. A piece of at most
/// `least_piece` points that is less than its part in either tiling lies where the tilings
/// disagree along a border, and so does a piece that is no supervoxel's majority in either
/// tiling; their points are left to be placed. Two pieces that one tiling joins and the
/// other parts are joined, unless the tiling that joins them has more parting than joining
/// edges between them (edges between supervoxels whose majorities are the two pieces); a
/// third piece joined to both still joins them. Where two objects' outlines cross, one
/// supervoxel can straddle both and join them by one convex edge among concave ones, and
/// the other tiling seldom does the same; one object's faces, which a tiling may leave
/// unjoined at a sharp edge, meet along convex edges in the other.
///
/// Throws std::invalid_argument when the tilings are of different lengths, or a supervoxel
/// index (of a point or an edge) is below -1 (0 for an edge) or not below the number of
/// points.
std::vector<int> reconcile_tilings(const Tiling& first, const Tiling& second,
                                   std::size_t least_piece);

/// Gives each point of no part (-1) the part most of its supervoxel's points are in, when
/// its supervoxel (-1: none) has points with a part; leaves the others at -1. Throws
/// std::invalid_argument for sizes that differ or a supervoxel not in -1..points-1.
void place_by_supervoxel(std::vector<int>& part, const std::vector<int>& supervoxel);

}  // namespace scenekb::perception::detail
