// Hue, saturation and value of a colour, and how far apart two hues are: what segmentation's
// colour split, the LINE-MOD&HS segment gate and the segment classifier compare colours by.
#pragma once

#include <algorithm>
#include <cmath>

namespace scenekb::perception::detail {

/// HSV's: hue in degrees 0..360, saturation and value 0..1.
struct Hsv {
  double hue = 0, saturation = 0, value = 0;
};

/// Of a colour whose channels are 0..255.
inline Hsv hsv_of(double r, double g, double b) {
  const double high = std::max({r, g, b}), low = std::min({r, g, b}), chroma = high - low;
  if (high <= 0 || chroma <= 0) return {0, 0, high / 255};
  double hue = 0;
  if (high == r)
    hue = std::fmod((g - b) / chroma + 6, 6);
  else if (high == g)
    hue = (b - r) / chroma + 2;
  else
    hue = (r - g) / chroma + 4;
  return {hue * 60, chroma / high, high / 255};
}

/// Degrees between two hues, the short way round the colour wheel: 0..180.
inline double hue_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360 - d);
}

/// Below this saturation a colour has no hue worth comparing (grey, white, black).
constexpr double kLeastHuedSaturation = 0.25;
/// Darker than this value, a pixel's hue is mostly noise.
constexpr double kLeastHuedValue = 0.15;

}  // namespace scenekb::perception::detail
