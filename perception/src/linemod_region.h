// Which part of an image OpenCV's LINE-MOD searches for a region a caller asks for: sizes
// its matching can take, on its pyramid's grid. Plain C++ (no OpenCV), internal to
// perception/.
#pragma once

#include <vector>

#include "scenekb/perception/linemod.h"

namespace scenekb::perception::detail {

/// Whether OpenCV's LINE-MOD (4.6) can search a width x height image with these sampling
/// steps, one per pyramid level (level l at half the size of level l - 1): at every level
/// the width a multiple of 16 and of T, the height a multiple of T. OpenCV's spreading ORs
/// each row 16 bytes at a time with aligned stores, so a row must start on 16 bytes (a
/// 240 x 240 crop, 120 columns at the second level, crashed it); its linearizing asserts T.
bool linemod_can_search(int width, int height, const std::vector<int>& steps);

/// The grid the searched region's corner and sizes keep to: the least common multiple of
/// T_l * 2^l over the levels (80 pixels for OpenCV's default T of 5 and 8). On it, the
/// region's pyramid levels and cells fall where the whole image's do.
int linemod_grid(const std::vector<int>& steps);

/// The least size a searched region must have beyond the largest template: OpenCV refines
/// a match at each level but the coarsest in a window of 16 cells about it, kept 8 cells
/// from the image's border (16 T_l 2^l pixels over the levels it refines at).
int linemod_refinement_border(const std::vector<int>& steps);

/// The region of a width x height image that LINE-MOD searches for `wanted`: `wanted`
/// clipped to the image and widened by `guard` pixels each way (so that what it holds is
/// away from the region's border, where the gradients and normals differ from the whole
/// image's), grown to at least least_width x least_height and to the smallest size that
/// linemod_can_search() takes, with its corner on linemod_grid(), kept inside the image.
/// The whole image when no smaller region fits or the image is no multiple of the grid;
/// an empty region (width 0) when nothing of `wanted` is in the image.
ImageRegion searched_region(const ImageRegion& wanted, int width, int height,
                            const std::vector<int>& steps, int least_width, int least_height,
                            int guard);

}  // namespace scenekb::perception::detail
