#include "flatten.h"

#include <algorithm>
#include <cmath>

namespace aniclipart::raster {

int cubic_piece_count(svg::Vec2 p0, svg::Vec2 p1, svg::Vec2 p2, svg::Vec2 p3, double tolerance) {
  const double d = std::max(svg::length(p0 - 2.0 * p1 + p2), svg::length(p1 - 2.0 * p2 + p3));
  if (!(d > 0)) return 1;
  const double n = std::ceil(std::sqrt(0.75 * d / tolerance));
  if (!(n < 256)) return 256;
  return std::max(1, static_cast<int>(n));
}

namespace {
void push_unique(std::vector<svg::Vec2>& out, svg::Vec2 p) {
  if (out.empty() || out.back() != p) out.push_back(p);
}
}  // namespace

Polyline flatten_contour(const svg::Contour& contour, const svg::Affine& view, double tolerance) {
  Polyline out;
  out.closed = contour.closed;
  const auto& pts = contour.points;
  if (pts.empty()) return out;
  out.points.reserve(pts.size() * 2);
  svg::Vec2 p0 = view.apply(pts[0]);
  push_unique(out.points, p0);
  for (size_t i = 0; i + 3 < pts.size(); i += 3) {
    const svg::Vec2 p1 = view.apply(pts[i + 1]), p2 = view.apply(pts[i + 2]), p3 = view.apply(pts[i + 3]);
    const int n = cubic_piece_count(p0, p1, p2, p3, tolerance);
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n, u = 1 - t;
      const double b0 = u * u * u, b1 = 3 * u * u * t, b2 = 3 * u * t * t, b3 = t * t * t;
      push_unique(out.points, {b0 * p0.x + b1 * p1.x + b2 * p2.x + b3 * p3.x,
                               b0 * p0.y + b1 * p1.y + b2 * p2.y + b3 * p3.y});
    }
    push_unique(out.points, p3);
    p0 = p3;
  }
  if (out.closed && out.points.size() > 1 && out.points.back() == out.points.front()) out.points.pop_back();
  return out;
}

}  // namespace aniclipart::raster
