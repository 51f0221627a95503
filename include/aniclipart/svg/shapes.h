// SVG basic shapes as cubic Bézier contours, in the element's user units.
#pragma once

#include <string_view>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// rect: rx/ry already resolved by the caller's "auto" rule; both are clamped here to half the
/// width / height. Starts at (x + rx, y) and runs clockwise (SVG 2 order); closed. Empty when
/// w <= 0 or h <= 0 (rendering disabled).
std::vector<Contour> rect_contours(double x, double y, double w, double h, double rx, double ry);

/// ellipse (circle: rx == ry): four quarter arcs from (cx + rx, cy), clockwise, closed, the last
/// point equal to the first. Empty when rx <= 0 or ry <= 0.
std::vector<Contour> ellipse_contours(double cx, double cy, double rx, double ry);

/// line: one open straight segment.
std::vector<Contour> line_contours(double x1, double y1, double x2, double y2);

/// polyline / polygon from a `points` attribute; an odd trailing coordinate or a syntax error ends
/// the list (what preceded is kept) and sets `error`. Polygons are closed. Empty with fewer than 2
/// points. `out_of_range` is set when a number overflowed.
std::vector<Contour> poly_contours(std::string_view points, bool closed, bool& error, bool& out_of_range);

}  // namespace aniclipart::svg
