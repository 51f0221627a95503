// Stroke geometry: the area a stroke covers, as a set of closed polygons with positive orientation
// (segment quads, join wedges, caps) whose nonzero union is the stroke. Output pixels.
#pragma once

#include <vector>

#include "aniclipart/svg/scene.h"
#include "flatten.h"

namespace aniclipart::raster {

/// A closed polygon, implicit closing edge.
using Polygon = std::vector<svg::Vec2>;

/// Appends the polygons covering the stroke of `line` with `style` (width, caps, joins, miter limit;
/// dashes are applied by dash_polyline first) to `out`. `tolerance` bounds the flattening error of
/// round joins and caps, in pixels.
void stroke_polyline(const Polyline& line, const svg::StrokeStyle& style, double tolerance,
                     std::vector<Polygon>& out);

/// Splits `line` into the open dashes of `style.dashes` / `style.dash_offset` (pixels). Returns the
/// line itself when the dash array is empty, all zeros, or has a negative entry (SVG: no dashing).
std::vector<Polyline> dash_polyline(const Polyline& line, const svg::StrokeStyle& style);

}  // namespace aniclipart::raster
