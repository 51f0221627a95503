#include "layer_geometry.h"

#include <algorithm>
#include <cmath>

#include "flatten.h"

namespace aniclipart::raster {
namespace {

using svg::Vec2;

bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

}  // namespace

template <typename T>
std::vector<FlatVertex> flatten_span(const ContourSpan& span, const T* pts, double tolerance, int fixed_pieces,
                                    bool closed, bool dedupe) {
  std::vector<FlatVertex> out;
  if (span.count <= 0) return out;
  auto at = [&](int64_t i) { return Vec2{static_cast<double>(pts[2 * i]), static_cast<double>(pts[2 * i + 1])}; };
  auto push = [&](const FlatVertex& v) {
    if (!finite(v.x, v.y)) return;
    if (!dedupe || out.empty() || out.back().x != v.x || out.back().y != v.y) out.push_back(v);
  };
  push({at(span.first).x, at(span.first).y, span.first, 0.0});
  for (int64_t c = span.first; c + 3 < span.first + span.count; c += 3) {
    const Vec2 p0 = at(c), p1 = at(c + 1), p2 = at(c + 2), p3 = at(c + 3);
    const int n = fixed_pieces > 0 ? fixed_pieces
                  : (finite(p1.x, p1.y) && finite(p2.x, p2.y) && finite(p0.x, p0.y) && finite(p3.x, p3.y))
                      ? cubic_piece_count(p0, p1, p2, p3, tolerance)
                      : 1;
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n, u = 1 - t;
      const double b0 = u * u * u, b1 = 3 * u * u * t, b2 = 3 * u * t * t, b3 = t * t * t;
      push({b0 * p0.x + b1 * p1.x + b2 * p2.x + b3 * p3.x, b0 * p0.y + b1 * p1.y + b2 * p2.y + b3 * p3.y, c, t});
    }
    push({p3.x, p3.y, c + 3, 0.0});
  }
  if (dedupe && closed && out.size() > 1 && out.back().x == out.front().x && out.back().y == out.front().y)
    out.pop_back();
  return out;
}

template <typename T>
LayerGeometry<T> build_layer_geometry(const RasterLayout& layout, const LayerSpec& layer, const T* points,
                                      bool with_derivatives, bool accumulate) {
  LayerGeometry<T> g;
  const auto& spans = layout.paths[layer.path];
  for (size_t ci = 0; ci < spans.size(); ++ci) {
    const bool closed = layer.stroke ? spans[ci].closed : true;
    std::vector<FlatVertex> flat = flatten_span(spans[ci], points, layout.tolerance, layout.fixed_pieces, closed, layer.stroke);
    if (!layer.stroke) {
      if (flat.size() > 2) {
        std::vector<Vec2> poly;
        poly.reserve(flat.size());
        for (const auto& v : flat) poly.push_back({v.x, v.y});
        g.polys.push_back(std::move(poly));
        g.flat.push_back(std::move(flat));
        g.flat_closed.push_back(true);
      }
      continue;
    }
    if (flat.empty()) continue;
    Polyline line;
    line.closed = closed;
    for (const auto& v : flat) line.points.push_back({v.x, v.y});
    const int contour = static_cast<int>(g.flat.size());
    g.flat.push_back(std::move(flat));
    g.flat_closed.push_back(closed);
    std::vector<bool> piece_closed;
    const auto pieces = dash_points(line, layer.stroke_style, &piece_closed);
    const int n = static_cast<int>(line.points.size());
    for (size_t k = 0; k < pieces.size(); ++k) {
      const auto& piece = pieces[k];
      std::vector<Vec2> pts;
      for (const auto& p : piece) pts.push_back(p.p);
      if (!with_derivatives) {
        stroke_outline<double>(pts, piece_closed[k], layer.stroke_style, layout.tolerance,
                               [&](OutlinePolygon<double>&& o) {
                                 std::vector<Vec2> poly;
                                 for (const auto& v : o.vertices) poly.push_back({v.x, v.y});
                                 g.polys.push_back(std::move(poly));
                               });
        continue;
      }
      stroke_outline<Dual<6>>(pts, piece_closed[k], layer.stroke_style, layout.tolerance,
                              [&](OutlinePolygon<Dual<6>>&& o) {
                                std::vector<Vec2> poly;
                                for (const auto& v : o.vertices) poly.push_back({v.x.v, v.y.v});
                                g.polys.push_back(std::move(poly));
                                StrokePolygon sp;
                                sp.contour = contour;
                                for (int r = 0; r < 3; ++r) {
                                  if (o.refs[r] < 0) continue;
                                  const DashPoint& dp = piece[o.refs[r]];
                                  sp.flat_index[r] = dp.index;
                                  sp.flat_next[r] = (dp.index + 1) % n;
                                  sp.u[r] = dp.t;
                                }
                                sp.outline = std::move(o);
                                g.strokes.push_back(std::move(sp));
                              });
    }
  }
  // Coverage grid over the polygons' box, clipped to the canvas (cover left of it is carried into
  // column 0, so the box may start at the left edge).
  double minx = INFINITY, miny = INFINITY, maxx = -INFINITY, maxy = -INFINITY;
  for (const auto& poly : g.polys)
    for (const Vec2& v : poly) {
      minx = std::min(minx, v.x), maxx = std::max(maxx, v.x);
      miny = std::min(miny, v.y), maxy = std::max(maxy, v.y);
    }
  if (!(minx <= maxx) || maxx <= 0 || minx >= layout.width || maxy <= 0 || miny >= layout.height) return g;
  g.x0 = static_cast<int>(std::max(0.0, std::floor(minx)));
  g.y0 = static_cast<int>(std::max(0.0, std::floor(miny)));
  g.w = static_cast<int>(std::min<double>(layout.width, std::ceil(maxx))) - g.x0;
  g.h = static_cast<int>(std::min<double>(layout.height, std::ceil(maxy))) - g.y0;
  if (g.w <= 0 || g.h <= 0) {
    g.w = g.h = 0;
    return g;
  }
  if (!accumulate) return g;
  g.wbar.assign(static_cast<size_t>(g.h) * (g.w + 1), T(0));
  CoverageGrid<T> grid{g.wbar.data(), g.x0, g.y0, g.w, g.h};
  for (const auto& poly : g.polys) {
    const size_t n = poly.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % n];
      accumulate_edge<T>(grid, T(a.x), T(a.y), T(b.x), T(b.y));
    }
  }
  for (int r = 0; r < g.h; ++r) winding_prefix_sum(g.wbar.data() + static_cast<size_t>(r) * (g.w + 1), g.w);
  return g;
}

namespace {

// Adds ∂L/∂(flattened vertex) into ∂L/∂(control points) through the Bernstein weights.
template <typename T>
inline void scatter_flat(const FlatVertex& v, double gx, double gy, T* grad_points) {
  if (v.t == 0) {
    grad_points[2 * v.c] += T(gx), grad_points[2 * v.c + 1] += T(gy);
    return;
  }
  const double t = v.t, u = 1 - t;
  const double b[4] = {u * u * u, 3 * u * u * t, 3 * u * t * t, t * t * t};
  for (int k = 0; k < 4; ++k) {
    grad_points[2 * (v.c + k)] += T(b[k] * gx);
    grad_points[2 * (v.c + k) + 1] += T(b[k] * gy);
  }
}

}  // namespace

template <typename T>
void scatter_polygon_gradients(const LayerSpec& layer, const LayerGeometry<T>& g,
                               const std::vector<std::vector<Vec2>>& dv, T* grad_points) {
  if (!layer.stroke) {
    for (size_t k = 0; k < g.flat.size(); ++k)
      for (size_t i = 0; i < g.flat[k].size(); ++i) scatter_flat(g.flat[k][i], dv[k][i].x, dv[k][i].y, grad_points);
    return;
  }
  for (size_t k = 0; k < g.strokes.size(); ++k) {
    const StrokePolygon& sp = g.strokes[k];
    const auto& flat = g.flat[sp.contour];
    for (size_t i = 0; i < sp.outline.vertices.size(); ++i) {
      const auto& v = sp.outline.vertices[i];
      const double gx = dv[k][i].x, gy = dv[k][i].y;
      if (gx == 0 && gy == 0) continue;
      for (int r = 0; r < 3; ++r) {
        if (sp.flat_index[r] < 0) continue;
        // ∂L/∂(dash point r) from the outline vertex's local derivatives.
        const double dx = gx * v.x.d[2 * r] + gy * v.y.d[2 * r];
        const double dy = gx * v.x.d[2 * r + 1] + gy * v.y.d[2 * r + 1];
        const double u = sp.u[r];
        scatter_flat(flat[sp.flat_index[r]], (1 - u) * dx, (1 - u) * dy, grad_points);
        if (u != 0) scatter_flat(flat[sp.flat_next[r]], u * dx, u * dy, grad_points);
      }
    }
  }
}

template void scatter_polygon_gradients<float>(const LayerSpec&, const LayerGeometry<float>&,
                                               const std::vector<std::vector<Vec2>>&, float*);
template void scatter_polygon_gradients<double>(const LayerSpec&, const LayerGeometry<double>&,
                                                const std::vector<std::vector<Vec2>>&, double*);
template std::vector<FlatVertex> flatten_span<float>(const ContourSpan&, const float*, double, int, bool, bool);
template std::vector<FlatVertex> flatten_span<double>(const ContourSpan&, const double*, double, int, bool, bool);
template LayerGeometry<float> build_layer_geometry<float>(const RasterLayout&, const LayerSpec&, const float*, bool,
                                                         bool);
template LayerGeometry<double> build_layer_geometry<double>(const RasterLayout&, const LayerSpec&, const double*,
                                                           bool, bool);

}  // namespace aniclipart::raster
