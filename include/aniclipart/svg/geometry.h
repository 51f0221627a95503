// Cubic Bézier geometry on svg::Scene data: evaluation, tight bounding boxes, arc length and
// equal-parameter splitting. All points are in the caller's coordinate system (canvas pixels for
// Scene data).
#pragma once

#include <array>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// An axis-aligned box; empty() until something is added.
struct Box {
  double x0 = 1, y0 = 1, x1 = 0, y1 = 0;  ///< min and max corners; x0 > x1 means empty
  bool empty() const { return x0 > x1 || y0 > y1; }
  double width() const { return empty() ? 0 : x1 - x0; }
  double height() const { return empty() ? 0 : y1 - y0; }
  void add(Vec2 p);
  void add(const Box& b);
};

/// One cubic segment: p[0] start, p[1], p[2] control points, p[3] end.
using Cubic = std::array<Vec2, 4>;

/// The segment `i` of contour `c` (0 <= i < c.segment_count()).
Cubic contour_segment(const Contour& c, size_t i);

/// Point on the cubic at parameter t in [0, 1].
Vec2 cubic_point(const Cubic& q, double t);

/// The tight bounding box of a cubic (its extrema, not its control polygon).
Box cubic_bbox(const Cubic& q);

/// The tight bounding box of every contour of a path (including a contour's lone start point).
Box contours_bbox(const std::vector<Contour>& contours);

/// Arc length of a cubic, accurate to about 1e-9 relative (adaptive Gauss–Legendre).
double cubic_length(const Cubic& q);

/// The piece of `q` between parameters t0 < t1 (blossoming, i.e. de Casteljau). The end points are
/// the de Casteljau points at t0 and t1, so consecutive pieces share them bit for bit, and they are
/// exactly q[0] / q[3] at t = 0 / 1.
Cubic cubic_piece(const Cubic& q, double t0, double t1);

/// A straight segment from a to b as a cubic with control points at 1/3 and 2/3.
Cubic line_cubic(Vec2 a, Vec2 b);

}  // namespace aniclipart::svg
