#include "aniclipart/svg/geometry.h"

#include <algorithm>
#include <cmath>

namespace aniclipart::svg {

void Box::add(Vec2 p) {
  if (empty()) {
    x0 = x1 = p.x;
    y0 = y1 = p.y;
    return;
  }
  x0 = std::min(x0, p.x);
  y0 = std::min(y0, p.y);
  x1 = std::max(x1, p.x);
  y1 = std::max(y1, p.y);
}

void Box::add(const Box& b) {
  if (b.empty()) return;
  add(Vec2{b.x0, b.y0});
  add(Vec2{b.x1, b.y1});
}

Cubic contour_segment(const Contour& c, size_t i) {
  return {c.points[3 * i], c.points[3 * i + 1], c.points[3 * i + 2], c.points[3 * i + 3]};
}

Vec2 cubic_point(const Cubic& q, double t) {
  if (t == 0) return q[0];
  if (t == 1) return q[3];
  const double s = 1 - t;
  const double b0 = s * s * s, b1 = 3 * s * s * t, b2 = 3 * s * t * t, b3 = t * t * t;
  return {b0 * q[0].x + b1 * q[1].x + b2 * q[2].x + b3 * q[3].x,
          b0 * q[0].y + b1 * q[1].y + b2 * q[2].y + b3 * q[3].y};
}

// Roots in (0,1) of the derivative of a 1-D cubic with coefficients p0..p3.
static int derivative_roots(double p0, double p1, double p2, double p3, double out[2]) {
  // B'(t)/3 = a t^2 + b t + c
  const double a = -p0 + 3 * p1 - 3 * p2 + p3;
  const double b = 2 * (p0 - 2 * p1 + p2);
  const double c = p1 - p0;
  int n = 0;
  const double scale = std::max({std::fabs(a), std::fabs(b), std::fabs(c)});
  if (scale == 0) return 0;
  if (std::fabs(a) <= 1e-12 * scale) {
    if (b != 0) {
      double t = -c / b;
      if (t > 0 && t < 1) out[n++] = t;
    }
    return n;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return 0;
  const double sq = std::sqrt(disc);
  // Numerically stable quadratic roots.
  const double qq = -0.5 * (b + (b >= 0 ? sq : -sq));
  double r1 = qq / a;
  double r2 = qq != 0 ? c / qq : r1;
  if (r1 > 0 && r1 < 1) out[n++] = r1;
  if (r2 > 0 && r2 < 1 && r2 != r1) out[n++] = r2;
  return n;
}

Box cubic_bbox(const Cubic& q) {
  Box b;
  b.add(q[0]);
  b.add(q[3]);
  double ts[2];
  int n = derivative_roots(q[0].x, q[1].x, q[2].x, q[3].x, ts);
  for (int i = 0; i < n; ++i) b.add(cubic_point(q, ts[i]));
  n = derivative_roots(q[0].y, q[1].y, q[2].y, q[3].y, ts);
  for (int i = 0; i < n; ++i) b.add(cubic_point(q, ts[i]));
  return b;
}

Box contours_bbox(const std::vector<Contour>& contours) {
  Box b;
  for (const Contour& c : contours) {
    if (c.points.empty()) continue;
    b.add(c.points[0]);
    for (size_t i = 0; i < c.segment_count(); ++i) b.add(cubic_bbox(contour_segment(c, i)));
  }
  return b;
}

static double speed(const Cubic& q, double t) {
  const double s = 1 - t;
  const Vec2 d = 3 * s * s * (q[1] - q[0]) + 6 * s * t * (q[2] - q[1]) + 3 * t * t * (q[3] - q[2]);
  return length(d);
}

// 8-point Gauss–Legendre on [a, b].
static double gauss8(const Cubic& q, double a, double b) {
  static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                              0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                              0.1012285362903763};
  const double m = 0.5 * (a + b), h = 0.5 * (b - a);
  double s = 0;
  for (int i = 0; i < 4; ++i) s += w[i] * (speed(q, m - h * x[i]) + speed(q, m + h * x[i]));
  return s * h;
}

static double adaptive_length(const Cubic& q, double a, double b, double whole, int depth) {
  const double m = 0.5 * (a + b);
  const double left = gauss8(q, a, m), right = gauss8(q, m, b);
  const double sum = left + right;
  if (depth >= 12 || std::fabs(sum - whole) <= 1e-10 * std::max(sum, 1e-300)) return sum;
  return adaptive_length(q, a, m, left, depth + 1) + adaptive_length(q, m, b, right, depth + 1);
}

double cubic_length(const Cubic& q) {
  if (q[0] == q[1] && q[1] == q[2] && q[2] == q[3]) return 0;
  return adaptive_length(q, 0, 1, gauss8(q, 0, 1), 0);
}

// Blossom (polar form) of the cubic at (u, v, w).
static Vec2 blossom(const Cubic& q, double u, double v, double w) {
  auto lerp = [](Vec2 a, Vec2 b, double t) { return Vec2{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; };
  const Vec2 a0 = lerp(q[0], q[1], u), a1 = lerp(q[1], q[2], u), a2 = lerp(q[2], q[3], u);
  const Vec2 b0 = lerp(a0, a1, v), b1 = lerp(a1, a2, v);
  return lerp(b0, b1, w);
}

Cubic cubic_piece(const Cubic& q, double t0, double t1) {
  Cubic r;
  r[0] = t0 == 0 ? q[0] : blossom(q, t0, t0, t0);
  r[1] = blossom(q, t0, t0, t1);
  r[2] = blossom(q, t0, t1, t1);
  r[3] = t1 == 1 ? q[3] : blossom(q, t1, t1, t1);
  return r;
}

Cubic line_cubic(Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  return {a, Vec2{a.x + d.x / 3, a.y + d.y / 3}, Vec2{a.x + 2 * d.x / 3, a.y + 2 * d.y / 3}, b};
}

}  // namespace aniclipart::svg
