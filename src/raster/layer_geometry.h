// The geometry of one paint layer in one frame: flattened fill polygons or stroke outline
// polygons, each vertex tracing back to the path's control points, and the layer's coverage grid.
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/raster/layout.h"
#include "coverage_kernel.h"
#include "stroke_outline.h"

namespace aniclipart::raster {

/// A flattened centreline point: Bernstein(t) over control points c..c+3 of the frame's point
/// array (t = 0: exactly control point c).
struct FlatVertex {
  double x = 0, y = 0;
  int64_t c = 0;
  double t = 0;
};

/// A stroke outline polygon whose vertex derivatives are taken with respect to up to three
/// "dash points"; each dash point is (1 − u)·flat[i] + u·flat[i + 1] of the contour's flattening.
struct StrokePolygon {
  OutlinePolygon<Dual<6>> outline;
  int contour = 0;                ///< index into LayerGeometry::flat
  int flat_index[3] = {-1, -1, -1};
  int flat_next[3] = {-1, -1, -1};
  double u[3] = {0, 0, 0};
};

template <typename T>
struct LayerGeometry {
  std::vector<std::vector<FlatVertex>> flat;  ///< per contour: fill polygon / stroke centreline
  std::vector<bool> flat_closed;
  std::vector<StrokePolygon> strokes;         ///< stroke layers only (built when derivatives are needed)
  std::vector<std::vector<svg::Vec2>> polys;  ///< the polygons to fill, values only
  int x0 = 0, y0 = 0, w = 0, h = 0;           ///< coverage grid box (pixels); 0 × 0 when nothing shows
  std::vector<T> wbar;                        ///< h rows of (w + 1): integrated winding number
                                              ///< (left empty when the grid is accumulated elsewhere)
  bool empty() const { return w <= 0 || h <= 0; }
};

/// Flattens the subpath `span` of the frame's points [N, 2] (output pixels) into FlatVertex
/// records: N pieces per cubic (`fixed_pieces`, or adaptive to `tolerance`). `dedupe` drops
/// consecutive duplicates and, when `closed`, a last vertex equal to the first (stroke centrelines:
/// a zero-length segment has no direction); fills keep every vertex (a zero-length edge adds no
/// cover, and dropping a vertex would hand its gradient to a neighbour). Non-finite points are skipped.
template <typename T>
std::vector<FlatVertex> flatten_span(const ContourSpan& span, const T* points, double tolerance, int fixed_pieces,
                                     bool closed, bool dedupe);

/// Builds the layer's polygons from the frame's points [N, 2] (output pixels) and its coverage grid
/// box; with `accumulate`, also the grid itself (W̄). With `with_derivatives`, stroke outlines also
/// carry their vertex derivatives.
template <typename T>
LayerGeometry<T> build_layer_geometry(const RasterLayout& layout, const LayerSpec& layer, const T* points,
                                      bool with_derivatives, bool accumulate = true);

/// Chain rule from the layer's polygon vertices back to the frame's control points: dv[p][i] is
/// ∂L/∂(vertex i of polygon p) (as LayerGeometry::polys); adds into grad_points [N, 2]. Fill
/// vertices go through the Bernstein weights of their flattening; stroke outline vertices first
/// through their dash-point derivatives (built `with_derivatives`).
template <typename T>
void scatter_polygon_gradients(const LayerSpec& layer, const LayerGeometry<T>& geometry,
                               const std::vector<std::vector<svg::Vec2>>& dv, T* grad_points);

}  // namespace aniclipart::raster
