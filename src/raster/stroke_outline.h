// Stroke geometry: the area a stroke covers, as a set of closed polygons with positive orientation
// (segment quads, join wedges, caps) whose nonzero union is the stroke. Output pixels.
//
// The construction is written once, templated on the scalar type: with double it builds the
// outline; with Dual<6> it also gives each outline vertex's derivatives with respect to the (at
// most three) centreline points it depends on, for the rasterizer's backward pass.
#pragma once

#include <functional>
#include <vector>

#include "aniclipart/svg/scene.h"
#include "dual.h"
#include "flatten.h"

namespace aniclipart::raster {

/// A closed polygon, implicit closing edge.
using Polygon = std::vector<svg::Vec2>;

/// A 2-D point over scalar S (double or Dual<N>).
template <typename S>
struct Point2 {
  S x, y;
};

/// One outline polygon with the centreline points it depends on: local derivative slot 2k, 2k+1
/// is the x, y of centreline point refs[k] (−1: unused slot).
template <typename S>
struct OutlinePolygon {
  std::vector<Point2<S>> vertices;
  int refs[3] = {-1, -1, -1};
};

/// Builds the stroke outline of the centreline `pts` (consecutive duplicates removed; `closed`
/// adds the closing segment and a join instead of caps) and hands each polygon to `emit`.
/// `tolerance` bounds the flattening error of round joins and caps in pixels.
template <typename S>
void stroke_outline(const std::vector<svg::Vec2>& pts, bool closed, const svg::StrokeStyle& style, double tolerance,
                    const std::function<void(OutlinePolygon<S>&&)>& emit);

extern template void stroke_outline<double>(const std::vector<svg::Vec2>&, bool, const svg::StrokeStyle&, double,
                                            const std::function<void(OutlinePolygon<double>&&)>&);
extern template void stroke_outline<Dual<6>>(const std::vector<svg::Vec2>&, bool, const svg::StrokeStyle&, double,
                                             const std::function<void(OutlinePolygon<Dual<6>>&&)>&);

/// Appends the polygons covering the stroke of `line` with `style` (dashes are applied by
/// dash_polyline first) to `out`.
void stroke_polyline(const Polyline& line, const svg::StrokeStyle& style, double tolerance,
                     std::vector<Polygon>& out);

/// One point of a dashed line: the point (1 − t)·line[index] + t·line[index + 1] of the source
/// polyline (t = 0 for the line's own points; index + 1 wraps for closed lines).
struct DashPoint {
  svg::Vec2 p;
  int index = 0;
  double t = 0;
};

/// Splits `line` into the open dashes of `style.dashes` / `style.dash_offset` (pixels). Returns the
/// line itself (one "dash", closed if the line is) when the dash array is empty, all zeros, or has
/// a negative entry (SVG: no dashing). `closed_out` tells whether each returned piece is closed.
std::vector<std::vector<DashPoint>> dash_points(const Polyline& line, const svg::StrokeStyle& style,
                                                std::vector<bool>* closed_out = nullptr);

/// dash_points() as plain polylines.
std::vector<Polyline> dash_polyline(const Polyline& line, const svg::StrokeStyle& style);

}  // namespace aniclipart::raster
