#include "linemod_region.h"

#include <algorithm>
#include <numeric>

namespace scenekb::perception::detail {

bool linemod_can_search(int width, int height, const std::vector<int>& steps) {
  if (width <= 0 || height <= 0 || steps.empty()) return false;
  for (std::size_t l = 0; l < steps.size(); ++l) {
    const int t = steps[l];
    const int w = width >> l, h = height >> l;
    if (t <= 0 || w == 0 || h == 0) return false;
    if (w % std::lcm(16, t) != 0 || h % t != 0) return false;
  }
  return true;
}

int linemod_grid(const std::vector<int>& steps) {
  long long grid = 1;
  for (std::size_t l = 0; l < steps.size(); ++l)
    grid = std::lcm(grid, static_cast<long long>(steps[l]) << l);
  return static_cast<int>(grid);
}

int linemod_refinement_border(const std::vector<int>& steps) {
  int border = 0;
  for (std::size_t l = 0; l + 1 < steps.size(); ++l)
    border = std::max(border, 16 * (steps[l] << l));
  return border;
}

ImageRegion searched_region(const ImageRegion& wanted, int width, int height,
                            const std::vector<int>& steps, int least_width, int least_height,
                            int guard) {
  // In 64 bits: a caller's x + width may not fit in an int.
  const long long in_x0 = std::max<long long>(0, wanted.x);
  const long long in_y0 = std::max<long long>(0, wanted.y);
  const long long in_x1 =
      std::min<long long>(width, static_cast<long long>(wanted.x) + std::max(0, wanted.width));
  const long long in_y1 =
      std::min<long long>(height, static_cast<long long>(wanted.y) + std::max(0, wanted.height));
  if (in_x1 <= in_x0 || in_y1 <= in_y0) return {};
  const long long x0 = std::max<long long>(0, in_x0 - guard);
  const long long y0 = std::max<long long>(0, in_y0 - guard);
  const long long x1 = std::min<long long>(width, in_x1 + guard);
  const long long y1 = std::min<long long>(height, in_y1 + guard);
  const ImageRegion whole{0, 0, width, height};
  const int grid = linemod_grid(steps);
  if (grid <= 0 || width % grid != 0 || height % grid != 0) return whole;
  const long long left = x0 / grid * grid, top = y0 / grid * grid;
  const long long need_w = std::max<long long>(x1 - left, least_width);
  const long long need_h = std::max<long long>(y1 - top, least_height);
  // The smallest searchable size that holds the need: at most (size / grid)^2 to try.
  long long best_w = width, best_h = height;
  for (long long w = (need_w + grid - 1) / grid * grid; w <= width; w += grid)
    for (long long h = (need_h + grid - 1) / grid * grid; h <= height; h += grid)
      if (w * h < best_w * best_h &&
          linemod_can_search(static_cast<int>(w), static_cast<int>(h), steps)) {
        best_w = w;
        best_h = h;
      }
  if (best_w == width && best_h == height) return whole;
  // Moved back inside by whole grid steps (the image is a multiple of the grid), it still
  // holds [x0, x1): width - best_w < left <= x0 when it moves, and x1 <= width.
  return {static_cast<int>(std::min(left, width - best_w)),
          static_cast<int>(std::min(top, height - best_h)), static_cast<int>(best_w),
          static_cast<int>(best_h)};
}

}  // namespace scenekb::perception::detail
