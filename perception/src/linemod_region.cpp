#include "linemod_region.h"

#include <algorithm>
#include <numeric>

namespace scenekb::perception::detail {

namespace {

// The sizes' conditions are separate for widths and heights (OpenCV's pyramid has at most
// a handful of levels; beyond 30, a shift would leave no pixel).
bool width_ok(int width, const std::vector<int>& steps) {
  if (width <= 0 || steps.empty() || steps.size() > 30) return false;
  for (std::size_t l = 0; l < steps.size(); ++l) {
    const int w = width >> l;
    if (steps[l] <= 0 || w == 0 || w % 16 != 0 || w % steps[l] != 0) return false;
  }
  return true;
}

bool height_ok(int height, const std::vector<int>& steps) {
  if (height <= 0 || steps.empty() || steps.size() > 30) return false;
  for (std::size_t l = 0; l < steps.size(); ++l) {
    const int h = height >> l;
    if (steps[l] <= 0 || h == 0 || h % steps[l] != 0) return false;
  }
  return true;
}

// The least length from `need` up to `limit`, on the grid, that `ok` takes; 0 for none.
template <typename Ok>
long long least_length(long long need, long long grid, int limit, Ok ok) {
  for (long long length = (need + grid - 1) / grid * grid; length <= limit; length += grid)
    if (ok(static_cast<int>(length))) return length;
  return 0;
}

}  // namespace

bool linemod_can_search(int width, int height, const std::vector<int>& steps) {
  return width_ok(width, steps) && height_ok(height, steps);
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
  // The smallest searchable size that holds the need, each side on its own: the sizes'
  // conditions are separate.
  const long long best_w = least_length(std::max<long long>(x1 - left, least_width), grid, width,
                                        [&](int w) { return width_ok(w, steps); });
  const long long best_h = least_length(std::max<long long>(y1 - top, least_height), grid, height,
                                        [&](int h) { return height_ok(h, steps); });
  if (best_w == 0 || best_h == 0 || (best_w == width && best_h == height)) return whole;
  // Moved back inside by whole grid steps (the image is a multiple of the grid), it still
  // holds [x0, x1): width - best_w < left <= x0 when it moves, and x1 <= width.
  return {static_cast<int>(std::min(left, width - best_w)),
          static_cast<int>(std::min(top, height - best_h)), static_cast<int>(best_w),
          static_cast<int>(best_h)};
}

}  // namespace scenekb::perception::detail
