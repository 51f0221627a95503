// Plain polygon helpers shared by the rigging stages.
#include "aniclipart/rig/outline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aniclipart::rig {

double signed_area(const std::vector<svg::Vec2>& ring) {
  double a = 0;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) a += svg::cross(ring[i], ring[(i + 1) % n]);
  return 0.5 * a;
}

namespace {

bool in_ring(const std::vector<svg::Vec2>& ring, svg::Vec2 p) {
  bool inside = false;
  const size_t n = ring.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const svg::Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double segment_distance(svg::Vec2 p, svg::Vec2 a, svg::Vec2 b) {
  const svg::Vec2 ab = b - a;
  const double l2 = svg::dot(ab, ab);
  double t = l2 > 0 ? svg::dot(p - a, ab) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return svg::length(p - (a + t * ab));
}

double ring_distance(const std::vector<svg::Vec2>& ring, svg::Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < ring.size(); ++i) d = std::min(d, segment_distance(p, ring[i], ring[(i + 1) % ring.size()]));
  return d;
}

int orient(svg::Vec2 a, svg::Vec2 b, svg::Vec2 c) {
  const double v = svg::cross(b - a, c - a);
  return v > 0 ? 1 : (v < 0 ? -1 : 0);
}

bool on_segment(svg::Vec2 a, svg::Vec2 b, svg::Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

bool segments_touch(svg::Vec2 a, svg::Vec2 b, svg::Vec2 c, svg::Vec2 d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

}  // namespace

bool point_in_outline(const OutlinePolygon& poly, svg::Vec2 p) {
  if (!in_ring(poly.outer, p)) return false;
  for (const auto& h : poly.holes)
    if (in_ring(h, p)) return false;
  return true;
}

double distance_to_outline(const OutlinePolygon& poly, svg::Vec2 p) {
  double d = ring_distance(poly.outer, p);
  for (const auto& h : poly.holes) d = std::min(d, ring_distance(h, p));
  return d;
}

bool ring_is_simple(const std::vector<svg::Vec2>& ring) {
  const size_t n = ring.size();
  if (n < 3) return false;
  // Bounding boxes sorted by min x: a sweep keeps this fast for the few hundred vertices we see.
  struct Box { double x0, x1, y0, y1; size_t i; };
  std::vector<Box> boxes(n);
  for (size_t i = 0; i < n; ++i) {
    const svg::Vec2 a = ring[i], b = ring[(i + 1) % n];
    if (a == b) return false;
    boxes[i] = {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y), i};
  }
  std::sort(boxes.begin(), boxes.end(), [](const Box& l, const Box& r) { return l.x0 < r.x0 || (l.x0 == r.x0 && l.i < r.i); });
  for (size_t u = 0; u < n; ++u) {
    for (size_t v = u + 1; v < n && boxes[v].x0 <= boxes[u].x1; ++v) {
      const Box &bu = boxes[u], &bv = boxes[v];
      if (bv.y0 > bu.y1 || bu.y0 > bv.y1) continue;
      const size_t i = bu.i, j = bv.i;
      const bool adjacent = (i + 1) % n == j || (j + 1) % n == i;
      const svg::Vec2 a = ring[i], b = ring[(i + 1) % n], c = ring[j], d = ring[(j + 1) % n];
      if (adjacent) {
        // Adjacent edges share one vertex; they must not overlap (fold back on each other).
        const svg::Vec2 shared = (i + 1) % n == j ? b : a;
        const svg::Vec2 p = (i + 1) % n == j ? a : b;
        const svg::Vec2 q = (i + 1) % n == j ? d : c;
        if (orient(p, shared, q) == 0 && svg::dot(p - shared, q - shared) > 0) return false;
        continue;
      }
      if (segments_touch(a, b, c, d)) return false;
    }
  }
  return true;
}

bool outlines_are_simple(const std::vector<OutlinePolygon>& polygons) {
  std::vector<const std::vector<svg::Vec2>*> rings;
  for (const auto& p : polygons) {
    rings.push_back(&p.outer);
    for (const auto& h : p.holes) rings.push_back(&h);
  }
  for (const auto* r : rings)
    if (!ring_is_simple(*r)) return false;
  // Edges of different rings must not touch: sweep over bounding boxes sorted by min x.
  struct Box { double x0, x1, y0, y1; size_t ring, i; };
  std::vector<Box> boxes;
  for (size_t k = 0; k < rings.size(); ++k) {
    const auto& r = *rings[k];
    for (size_t i = 0; i < r.size(); ++i) {
      const svg::Vec2 a = r[i], b = r[(i + 1) % r.size()];
      boxes.push_back({std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y), k, i});
    }
  }
  std::sort(boxes.begin(), boxes.end(), [](const Box& l, const Box& r) { return l.x0 < r.x0; });
  for (size_t u = 0; u < boxes.size(); ++u)
    for (size_t v = u + 1; v < boxes.size() && boxes[v].x0 <= boxes[u].x1; ++v) {
      const Box &bu = boxes[u], &bv = boxes[v];
      if (bu.ring == bv.ring || bv.y0 > bu.y1 || bu.y0 > bv.y1) continue;
      const auto& ru = *rings[bu.ring];
      const auto& rv = *rings[bv.ring];
      if (segments_touch(ru[bu.i], ru[(bu.i + 1) % ru.size()], rv[bv.i], rv[(bv.i + 1) % rv.size()])) return false;
    }
  return true;
}

}  // namespace aniclipart::rig
