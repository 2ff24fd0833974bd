// LCCP's grouping of supervoxels into convex parts, written so that its result depends on
// the graph alone. PCL's LCCPSegmentation keeps its supervoxels in a boost graph whose
// vertex set is ordered by heap address: it numbers parts, and merges small parts, in that
// order, so two runs in one process could part one cluster differently (learn20's stack,
// seen under ASan); and it grows parts by recursion, one call per supervoxel. Plain C++
// (no PCL), internal to perception/.
#pragma once

#include <cstddef>
#include <vector>

#include "tiling_consensus.h"

namespace scenekb::perception::detail {

/// The convex part of each of `supervoxels` supervoxels (0..n-1), numbered 1..k in the order
/// of each part's lowest supervoxel:
/// - the parts are the connected components of the edges that join (`Tiling::Edge::joins`);
/// - then, pass after pass until a pass merges nothing, each part of at most
///   `min_part_size` supervoxels, in order, joins its largest neighbouring part (adjacent by
///   any edge) that is at least as large (ties: the lowest-numbered), unless that part was
///   itself merged away in this pass (LCCP's mergeSmallSegments, in a defined order).
///
/// Iterative: the depth of nothing grows with the input. The order of `edges` does not
/// matter. Throws std::invalid_argument for an edge whose end is not below `supervoxels`.
std::vector<int> group_convex(std::size_t supervoxels, const std::vector<Tiling::Edge>& edges,
                              std::size_t min_part_size);

}  // namespace scenekb::perception::detail
