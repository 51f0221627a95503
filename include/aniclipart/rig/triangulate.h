// Quality triangle mesh of outline polygons with keypoints as vertices: CGAL constrained Delaunay
// triangulation refined to a minimum angle and a maximum area (Triangle's `pq20a30`).
#pragma once

#include <array>
#include <vector>

#include "aniclipart/rig/outline.h"

namespace aniclipart::rig {

/// A triangle mesh in canvas pixels.
struct Mesh {
  std::vector<svg::Vec2> vertices;            ///< #V by 2
  std::vector<std::array<int, 3>> triangles;  ///< #F by 3 vertex indices
};

struct TriangulateOptions {
  double min_angle = 20;   ///< degrees, in (0, 30]; above 20.7° termination is not guaranteed (a step cap applies)
  double max_area = 30;    ///< canvas px², > 0
  long max_vertices = 400000;  ///< refinement stops with an error past this many vertices
};

/// Meshes the interior of `polygons` (outer rings with holes; several components allowed) with the
/// `keypoints` (#K by 2) inserted as vertices; `keypoint_vertices` receives the mesh vertex of each
/// keypoint (#K). Triangles are those of odd nesting depth (inside an outer ring, outside its holes).
/// Boundary segments may be split. Triangles are listed in a deterministic order; their vertices are
/// ordered with positive signed area on the raw numbers (counter-clockwise for y up).
/// Throws input_error("", …) when keypoints coincide (closer than 1e-6 px) or lie outside every
/// polygon, and when refinement exceeds max_vertices.
Mesh triangulate_outlines(const std::vector<OutlinePolygon>& polygons, const std::vector<svg::Vec2>& keypoints,
                          const TriangulateOptions& options, std::vector<int>* keypoint_vertices);

/// Smallest interior angle of triangle t, degrees.
double triangle_min_angle(const Mesh& mesh, int t);
/// Area of triangle t, canvas px² (unsigned).
double triangle_area(const Mesh& mesh, int t);

}  // namespace aniclipart::rig
