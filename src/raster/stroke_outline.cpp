#include "stroke_outline.h"

#include <algorithm>
#include <cmath>

namespace aniclipart::raster {
namespace {

using svg::Vec2;

constexpr double kPi = 3.14159265358979323846;

Vec2 unit(Vec2 v) {
  const double l = svg::length(v);
  return l > 0 ? (1.0 / l) * v : Vec2{0, 0};
}
Vec2 left_normal(Vec2 d) { return {-d.y, d.x}; }

double signed_area(const Polygon& p) {
  double a = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) a += svg::cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

void emit(Polygon&& p, std::vector<Polygon>& out) {
  if (p.size() < 3) return;
  if (signed_area(p) < 0) std::reverse(p.begin(), p.end());
  out.push_back(std::move(p));
}

int arc_steps(double radius, double angle, double tolerance) {
  if (radius <= tolerance) return std::max(1, static_cast<int>(std::ceil(angle / (kPi / 2))));
  const double step = 2 * std::acos(std::max(-1.0, 1 - tolerance / radius));
  return std::max(1, std::min(1024, static_cast<int>(std::ceil(std::fabs(angle) / step))));
}

// Points on the circle (c, r) from angle a0 sweeping `sweep` radians (both ends included).
void append_arc(Polygon& p, Vec2 c, double r, double a0, double sweep, double tolerance) {
  const int n = arc_steps(r, sweep, tolerance);
  for (int k = 0; k <= n; ++k) {
    const double a = a0 + sweep * k / n;
    p.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
}

void emit_disc(Vec2 c, double r, double tolerance, std::vector<Polygon>& out) {
  Polygon p;
  append_arc(p, c, r, 0, 2 * kPi, tolerance);
  p.pop_back();
  emit(std::move(p), out);
}

// Join at vertex p between incoming direction d1 and outgoing d2 (unit vectors).
void emit_join(Vec2 p, Vec2 d1, Vec2 d2, const svg::StrokeStyle& s, double h, double tolerance,
               std::vector<Polygon>& out) {
  const double cr = svg::cross(d1, d2), dt = svg::dot(d1, d2);
  if (std::fabs(cr) < 1e-12 && dt > 0) return;  // straight on
  // The outer side is opposite to the turn.
  const double side = cr > 0 ? -1.0 : 1.0;
  const Vec2 n1 = side * left_normal(d1), n2 = side * left_normal(d2);
  const Vec2 o1 = p + h * n1, o2 = p + h * n2;
  if (s.join == svg::LineJoin::Round) {
    if (std::fabs(cr) < 1e-12) {  // full reversal: a half disc would do, the disc is simpler
      emit_disc(p, h, tolerance, out);
      return;
    }
    const double a0 = std::atan2(n1.y, n1.x);
    double sweep = std::atan2(n2.y, n2.x) - a0;
    while (sweep > kPi) sweep -= 2 * kPi;
    while (sweep < -kPi) sweep += 2 * kPi;
    Polygon w{p};
    append_arc(w, p, h, a0, sweep, tolerance);
    emit(std::move(w), out);
    return;
  }
  if (s.join == svg::LineJoin::Miter) {
    const Vec2 sum = n1 + n2;
    const double len2 = svg::dot(sum, sum);
    // miter length / stroke width = 1 / cos(turn/2) = 2 / |n1 + n2|
    if (len2 > 1e-24 && 2.0 / std::sqrt(len2) <= s.miter_limit) {
      emit(Polygon{p, o1, p + (2 * h / len2) * sum, o2}, out);
      return;
    }
  }
  emit(Polygon{p, o1, o2}, out);  // bevel (and miters over the limit)
}

void emit_cap(Vec2 end, Vec2 d, const svg::StrokeStyle& s, double h, double tolerance,
              std::vector<Polygon>& out) {
  // d points outward, away from the line.
  const Vec2 n = left_normal(d);
  if (s.cap == svg::LineCap::Square) {
    emit(Polygon{end + h * n, end + h * n + h * d, end - h * n + h * d, end - h * n}, out);
  } else if (s.cap == svg::LineCap::Round) {
    Polygon p;
    const double a0 = std::atan2(n.y, n.x);
    // From +n through d to −n: the sweep direction that passes through d.
    const double sweep = svg::cross(n, d) > 0 ? kPi : -kPi;
    append_arc(p, end, h, a0, sweep, tolerance);
    emit(std::move(p), out);
  }
}

}  // namespace

void stroke_polyline(const Polyline& line, const svg::StrokeStyle& style, double tolerance,
                     std::vector<Polygon>& out) {
  const double h = 0.5 * style.width;
  if (!(h > 0)) return;
  const auto& pts = line.points;
  const size_t n = pts.size();
  if (n == 0) return;
  if (n == 1) {  // zero-length subpath: caps only (SVG: round → dot, square → square)
    if (style.cap == svg::LineCap::Round) emit_disc(pts[0], h, tolerance, out);
    if (style.cap == svg::LineCap::Square)
      emit(Polygon{{pts[0].x - h, pts[0].y - h}, {pts[0].x + h, pts[0].y - h}, {pts[0].x + h, pts[0].y + h},
                   {pts[0].x - h, pts[0].y + h}},
           out);
    return;
  }
  const bool closed = line.closed && n > 2;
  const size_t seg_count = closed ? n : n - 1;
  std::vector<Vec2> dir(seg_count);
  for (size_t i = 0; i < seg_count; ++i) dir[i] = unit(pts[(i + 1) % n] - pts[i]);
  for (size_t i = 0; i < seg_count; ++i) {
    const Vec2 a = pts[i], b = pts[(i + 1) % n];
    const Vec2 nn = h * left_normal(dir[i]);
    emit(Polygon{a + nn, b + nn, b - nn, a - nn}, out);
  }
  for (size_t i = 1; i < seg_count; ++i) emit_join(pts[i], dir[i - 1], dir[i], style, h, tolerance, out);
  if (closed) {
    emit_join(pts[0], dir[seg_count - 1], dir[0], style, h, tolerance, out);
  } else {
    emit_cap(pts[0], -1.0 * dir[0], style, h, tolerance, out);
    emit_cap(pts[n - 1], dir[seg_count - 1], style, h, tolerance, out);
  }
}

std::vector<Polyline> dash_polyline(const Polyline& line, const svg::StrokeStyle& style) {
  std::vector<double> pattern = style.dashes;
  double total = 0;
  for (double d : pattern) {
    if (d < 0 || !std::isfinite(d)) return {line};
    total += d;
  }
  if (pattern.empty() || !(total > 0)) return {line};
  if (pattern.size() % 2 == 1) pattern.insert(pattern.end(), style.dashes.begin(), style.dashes.end());
  total = 0;
  for (double d : pattern) total += d;

  std::vector<Vec2> pts = line.points;
  if (line.closed && pts.size() > 1) pts.push_back(pts.front());
  // Position in the pattern at the start of the line.
  double offset = std::fmod(style.dash_offset, total);
  if (offset < 0) offset += total;
  size_t idx = 0;
  while (offset >= pattern[idx]) {
    offset -= pattern[idx];
    idx = (idx + 1) % pattern.size();
  }
  double remaining = pattern[idx] - offset;  // length left in the current dash or gap
  bool on = idx % 2 == 0;

  std::vector<Polyline> dashes;
  Polyline cur;
  if (on && !pts.empty()) cur.points.push_back(pts[0]);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    Vec2 a = pts[i];
    const Vec2 b = pts[i + 1];
    double seg = svg::length(b - a);
    while (seg > remaining) {
      const Vec2 p = a + (remaining / seg) * (b - a);
      if (on) {
        cur.points.push_back(p);
        dashes.push_back(std::move(cur));
        cur = Polyline{};
      } else {
        cur.points.push_back(p);
      }
      on = !on;
      seg -= remaining;
      a = p;
      idx = (idx + 1) % pattern.size();
      remaining = pattern[idx];
    }
    remaining -= seg;
    if (on) cur.points.push_back(b);
  }
  if (on && cur.points.size() > 1) dashes.push_back(std::move(cur));
  for (auto& d : dashes) {
    d.points.erase(std::unique(d.points.begin(), d.points.end(),
                               [](Vec2 p, Vec2 q) { return p == q; }),
                   d.points.end());
  }
  return dashes;
}

}  // namespace aniclipart::raster
