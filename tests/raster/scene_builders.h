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

/// An open or closed contour stroked in a translucent green, `width` px wide.
inline svg::Path stroked(svg::Contour c, svg::LineCap cap, svg::LineJoin join, double width) {
  svg::Path p;
  p.element = "path";
  p.contours.push_back(std::move(c));
  p.stroke = solid(0.1f, 0.6f, 0.3f, 0.9f);
  p.stroke_style.width = width;
  p.stroke_style.cap = cap;
  p.stroke_style.join = join;
  return p;
}

/// A three-stop gradient over the 48 × 40 canvas of mixed_scene().
inline svg::Paint gradient_paint(svg::Gradient::Type type, svg::Spread spread) {
  svg::Paint p;
  p.kind = svg::Paint::Kind::Gradient;
  p.gradient.type = type;
  p.gradient.spread = spread;
  p.gradient.p0 = {6.1, 5.2};
  p.gradient.p1 = {30.3, 28.2};
  p.gradient.center = {20.2, 18.1};
  p.gradient.focal = {17.3, 15.9};
  p.gradient.radius = 9.4;
  p.gradient.stops = {{0, {1, 0, 0, 1}}, {0.4f, {0.2f, 0.9f, 0.1f, 0.8f}}, {1, {0, 0, 1, 0.5f}}};
  return p;
}

/// Everything at once (48 × 40): curves, a self-intersecting evenodd path with a hole, translucent
/// overlaps, a nested opacity group, linear and radial gradients, fill plus stroke with element
/// opacity (its own group), strokes with joins, caps and dashes, and a path that leaves the canvas on
/// the left.
inline svg::Scene mixed_scene() {
  std::vector<svg::Path> paths;
  svg::Contour lopsided = circle_contour(14.3, 13.6, 9.7);
  lopsided.points[4] = {9.1, 27.3};
  paths.push_back(filled(lopsided, solid(0.8f, 0.2f, 0.1f, 0.9f)));
  svg::Path star = filled(polygon_contour({{5.3, 6.1}, {40.2, 30.7}, {39.6, 5.8}, {6.4, 33.9}}), solid(0.2f, 0.3f, 0.9f, 0.7f));
  star.fill_rule = svg::FillRule::EvenOdd;
  star.contours.push_back(polygon_contour({{18.2, 14.3}, {27.7, 14.9}, {22.1, 23.4}}));
  paths.push_back(star);
  paths.push_back(filled(circle_contour(30.5, 22.4, 8.1), gradient_paint(svg::Gradient::Type::Linear, svg::Spread::Pad)));
  paths.push_back(filled(circle_contour(-2.5, 20.4, 7.3), solid(0.3f, 1, 0.2f, 0.8f)));  // clipped on the left
  svg::Path both = filled(circle_contour(22.4, 17.9, 6.2), gradient_paint(svg::Gradient::Type::Radial, svg::Spread::Reflect));
  both.stroke = solid(0.1f, 0.1f, 0.1f);
  both.stroke_style.width = 1.6;
  both.opacity = 0.7f;
  paths.push_back(both);
  paths.push_back(stroked(open_contour({{3.2, 4.3}, {15.7, 30.2}, {24.6, 7.9}, {44.1, 33.4}}), svg::LineCap::Round,
                          svg::LineJoin::Miter, 2.3));
  svg::Path dashed = stroked(circle_contour(24.2, 20.1, 12.3), svg::LineCap::Square, svg::LineJoin::Round, 1.7);
  dashed.stroke_style.dashes = {4.1, 2.7};
  paths.push_back(dashed);
  svg::Scene s = scene_of(48, 40, paths);
  // Groups hold runs of consecutive paths, as an SVG tree gives them: outer = paths 1–4, inner
  // (inside outer) = paths 2–3; path 4 (fill + stroke, opacity 0.7) is its own group inside outer.
  s.opacity_groups.push_back({"outer", 0.8f, -1});
  s.opacity_groups.push_back({"inner", 0.6f, 0});
  s.paths[1].opacity_group = 0;
  s.paths[2].opacity_group = 1;
  s.paths[3].opacity_group = 1;
  s.paths[4].opacity_group = 0;
  return s;
}

/// Clip paths and masks (40 × 36): a translucent group clipped by an evenodd alpha mask whose own
/// group is clipped again (nested clip); a fill + stroke under a luminance mask of a gradient and a
/// grey shape; a path whose clip covers only part of it; a masked path inside an opacity group.
inline svg::Scene masked_scene() {
  using Role = svg::OpacityGroup::Role;
  std::vector<svg::Path> paths;
  svg::Scene s;
  auto group = [&](const char* id, float opacity, int parent, Role role) {
    s.opacity_groups.push_back({id, opacity, parent, role});
    return static_cast<int>(s.opacity_groups.size()) - 1;
  };
  auto add = [&](svg::Path p, int g) {
    p.opacity_group = g;
    s.paths.push_back(std::move(p));
  };
  // 1. group g0 (opacity 0.8): two paths; clip g1 (alpha): an evenodd pair of black shapes, whose
  //    own clip g2 (alpha) is a circle.
  const int g0 = group("clipped", 0.8f, -1, Role::Content);
  add(filled(circle_contour(12.2, 12.7, 8.3), solid(0.9f, 0.2f, 0.1f, 0.9f)), g0);
  add(filled(polygon_contour({{6.1, 16.2}, {24.3, 9.8}, {19.7, 25.1}}), solid(0.1f, 0.4f, 0.9f, 0.7f)), g0);
  const int g1 = group("clip1", 1, g0, Role::MaskAlpha);
  svg::Path clip = filled(polygon_contour({{3.4, 4.2}, {22.8, 5.1}, {21.6, 23.3}, {4.9, 22.1}}), solid(0, 0, 0));
  clip.contours.push_back(polygon_contour({{9.3, 9.8}, {15.6, 10.4}, {12.7, 16.9}}));
  clip.fill_rule = svg::FillRule::EvenOdd;
  add(clip, g1);
  const int g2 = group("clip2", 1, g1, Role::MaskAlpha);
  add(filled(circle_contour(13.1, 13.4, 9.6), solid(0, 0, 0)), g2);
  // 2. a fill + stroke under a luminance mask (gradient + grey shape).
  const int g3 = group("masked", 1, -1, Role::Content);
  svg::Path both = filled(circle_contour(27.4, 20.9, 7.2), solid(0.2f, 0.8f, 0.3f));
  both.stroke = solid(0.1f, 0.1f, 0.1f);
  both.stroke_style.width = 1.4;
  add(both, g3);
  const int g4 = group("mask", 1, g3, Role::MaskLuminance);
  add(filled(polygon_contour({{18.2, 12.1}, {37.3, 13.4}, {35.9, 30.2}, {19.1, 29.6}}),
             gradient_paint(svg::Gradient::Type::Linear, svg::Spread::Pad)), g4);
  add(filled(circle_contour(24.6, 25.3, 4.4), solid(0.6f, 0.7f, 0.5f, 0.8f)), g4);
  // 3. a masked path inside an opacity group; the mask only covers part of the path.
  const int g5 = group("outer", 0.7f, -1, Role::Content);
  const int g6 = group("host", 1, g5, Role::Content);
  add(filled(polygon_contour({{26.1, 3.2}, {38.4, 4.1}, {37.2, 14.6}, {27.3, 13.8}}), solid(0.7f, 0.3f, 0.8f)), g6);
  const int g7 = group("half", 1, g6, Role::MaskAlpha);
  add(filled(polygon_contour({{24.2, 2.1}, {33.3, 1.8}, {32.6, 16.2}, {23.7, 15.9}}), solid(0, 0, 0, 0.9f)), g7);
  s.width = 40;
  s.height = 36;
  return s;
}

}  // namespace aniclipart::test
