// Binding path points to a mesh (barycentric coordinates), and splitting path segments where they
// cross mesh edges (AniClipart's need_subdivide, reference-implementation.md §4.4). Canvas pixels.
#pragma once

#include <array>
#include <vector>

#include "aniclipart/rig/triangulate.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// Where one point sits in a mesh: triangle index and barycentric weights (sum 1).
struct PointBinding {
  int layer = 0;
  int triangle = -1;
  std::array<double, 3> weights{0, 0, 0};
};

/// Binds every point (#P by 2) to the triangle that contains it best: among triangles whose
/// barycentric coordinates are all ≥ −tolerance, the one with the largest smallest coordinate (ties:
/// lowest index). A point in no triangle goes to the nearest triangle if it lies within
/// `snap_distance` pixels of it, with its weights clamped to [0, 1]; otherwise triangle stays −1.
/// Returns #P bindings with layer = `layer`.
std::vector<PointBinding> bind_points(const Mesh& mesh, const std::vector<svg::Vec2>& points, int layer = 0,
                                      double tolerance = 1e-9, double snap_distance = 1e-3);

/// The point a binding maps to on `mesh` (Σ w_i v_i).
svg::Vec2 bound_position(const Mesh& mesh, const PointBinding& binding);

/// Splits every cubic segment of `contours` at each parameter where it crosses a mesh edge, so each
/// piece lies in one triangle (up to its control points). Crossings closer than `min_length` pixels
/// (along the curve) to a segment end or to each other are merged, so no zero-length piece appears.
/// A closed contour keeps its closing behaviour. Returns the new contours.
std::vector<svg::Contour> subdivide_at_mesh_edges(const std::vector<svg::Contour>& contours, const Mesh& mesh,
                                                  double min_length = 1e-3);

}  // namespace aniclipart::rig
