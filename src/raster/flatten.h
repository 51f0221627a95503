// Flattening of cubic Bézier contours into polylines, linear in the control points.
#pragma once

#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// A flattened subpath in output pixels.
struct Polyline {
  std::vector<svg::Vec2> points;  ///< consecutive duplicates removed
  bool closed = false;            ///< a closing edge from back() to front() is implied
};

/// Number of uniform pieces for one cubic so that the chord error is at most `tolerance` pixels:
/// N = clamp(ceil(sqrt(0.75·D/ε)), 1, 256), D = max(|P0−2P1+P2|, |P1−2P2+P3|).
int cubic_piece_count(svg::Vec2 p0, svg::Vec2 p1, svg::Vec2 p2, svg::Vec2 p3, double tolerance);

}  // namespace aniclipart::raster
