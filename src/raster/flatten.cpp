#include "flatten.h"

#include <algorithm>
#include <cmath>

namespace aniclipart::raster {

int cubic_piece_count(svg::Vec2 p0, svg::Vec2 p1, svg::Vec2 p2, svg::Vec2 p3, double tolerance) {
  const double d = std::max(svg::length(p0 - 2.0 * p1 + p2), svg::length(p1 - 2.0 * p2 + p3));
  if (!(d > 0)) return 1;
  const double n = std::ceil(std::sqrt(0.75 * d / tolerance));
  if (!(n < 256)) return 256;
  return std::max(1, static_cast<int>(n));
}

}  // namespace aniclipart::raster
