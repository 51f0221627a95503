// Outline polygons and skeleton graphs: the plain geometry types the rigging stages pass along.
// Coordinates are canvas pixels, x right, y down.
#pragma once

#include <array>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// One connected region: an outer ring and its holes. Rings are open (the last point is not a
/// repeat of the first), without consecutive duplicates. Orientation follows CGAL on the raw
/// numbers: `outer` has positive signed area (CCW in x-right/y-up terms), every hole negative.
struct OutlinePolygon {
  std::vector<svg::Vec2> outer;               ///< #outer by 2, ≥ 3 points
  std::vector<std::vector<svg::Vec2>> holes;  ///< each #hole by 2, ≥ 3 points
};

/// An undirected graph embedded in the canvas: skeleton nodes and bones.
struct SkeletonGraph {
  std::vector<svg::Vec2> nodes;           ///< #N by 2 node positions
  std::vector<std::array<int, 2>> edges;  ///< #E by 2 node indices, i < j, sorted, no duplicates
};

/// Signed area of a ring by the shoelace formula on the raw numbers (positive = CCW for CGAL).
double signed_area(const std::vector<svg::Vec2>& ring);

/// True when `p` lies inside `poly` (inside the outer ring and outside every hole), even-odd test.
bool point_in_outline(const OutlinePolygon& poly, svg::Vec2 p);

/// Distance from `p` to the nearest edge of any ring of `poly`.
double distance_to_outline(const OutlinePolygon& poly, svg::Vec2 p);

/// True when the ring has no repeated vertex and no two non-adjacent edges touch or cross.
bool ring_is_simple(const std::vector<svg::Vec2>& ring);

/// True when every ring of every polygon is simple and no two rings touch or cross (so a
/// constrained triangulation of all of them needs no intersection points).
bool outlines_are_simple(const std::vector<OutlinePolygon>& polygons);

}  // namespace aniclipart::rig
