// Small hand-made scenes for the rasterizer tests (no SVG parser involved).
#pragma once

#include <cmath>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::test {

/// A closed contour of straight segments through `pts` (cubics with control points on the chords).
inline svg::Contour polygon_contour(const std::vector<svg::Vec2>& pts) {
  svg::Contour c;
  c.closed = true;
  c.points.push_back(pts[0]);
  for (size_t i = 1; i <= pts.size(); ++i) {
    const svg::Vec2 a = pts[i - 1], b = pts[i % pts.size()];
    c.points.push_back(a + (1.0 / 3) * (b - a));
    c.points.push_back(a + (2.0 / 3) * (b - a));
    c.points.push_back(b);
  }
  return c;
}

/// An open polyline contour (straight cubic segments).
inline svg::Contour open_contour(const std::vector<svg::Vec2>& pts) {
  svg::Contour c = polygon_contour(pts);
  c.closed = false;
  c.points.resize(1 + 3 * (pts.size() - 1));
  return c;
}

/// A circle of radius r about (cx, cy) from four cubic quarter arcs (k = 0.5523).
inline svg::Contour circle_contour(double cx, double cy, double r) {
  const double k = 0.5522847498307936 * r;
  svg::Contour c;
  c.closed = true;
  c.points = {{cx + r, cy},     {cx + r, cy + k}, {cx + k, cy + r}, {cx, cy + r},     {cx - k, cy + r},
              {cx - r, cy + k}, {cx - r, cy},     {cx - r, cy - k}, {cx - k, cy - r}, {cx, cy - r},
              {cx + k, cy - r}, {cx + r, cy - k}, {cx + r, cy}};
  return c;
}

inline svg::Paint solid(float r, float g, float b, float a = 1, float opacity = 1) {
  svg::Paint p;
  p.kind = svg::Paint::Kind::Solid;
  p.color = {r, g, b, a};
  p.opacity = opacity;
  return p;
}

inline svg::Path filled(svg::Contour c, svg::Paint paint) {
  svg::Path p;
  p.element = "path";
  p.contours.push_back(std::move(c));
  p.fill = paint;
  return p;
}

inline svg::Scene scene_of(double w, double h, std::vector<svg::Path> paths) {
  svg::Scene s;
  s.width = w;
  s.height = h;
  s.paths = std::move(paths);
  return s;
}

}  // namespace aniclipart::test
