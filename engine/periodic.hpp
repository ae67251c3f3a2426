// The periodic box in x and y (docs/model.md "Scene"), z open: the one wrap
// and the one minimum image that every stage uses.
#pragma once

#include <cmath>
#include <cstdint>

namespace granstudy {

// x into [0, L) (L itself only by rounding of a tiny negative x: callers that
// bin by position clamp or test for it).
inline double wrap_periodic(double x, double L) { return x - L * std::floor(x / L); }

// The minimum image of a separation d, |d| < 1.5 L (positions wrapped at the
// last neighbor build, so |d| < L + 2 skin), and how many L were taken off.
struct PeriodicImage {
  double d;
  std::int8_t shift;  // d_image = d - shift L
};
inline PeriodicImage min_image(double d, double L) {
  if (d > 0.5 * L) return {d - L, 1};
  if (d < -0.5 * L) return {d + L, -1};
  return {d, 0};
}

}  // namespace granstudy
