#include "aniclipart/svg/arc_to_cubics.h"

#include <algorithm>
#include <cmath>

namespace aniclipart::svg {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Signed angle from u to v (F.6.5.4).
double vector_angle(double ux, double uy, double vx, double vy) {
  const double a = std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
  return a;
}
}  // namespace

void arc_to_cubics(Vec2 from, double rx, double ry, double x_axis_rotation_deg, bool large_arc,
                   bool sweep, Vec2 to, std::vector<Cubic>& out) {
  // F.6.2: out-of-range parameters.
  if (from == to) return;
  rx = std::fabs(rx);
  ry = std::fabs(ry);
  if (rx == 0 || ry == 0) {
    out.push_back(line_cubic(from, to));
    return;
  }
  const double phi = std::fmod(x_axis_rotation_deg, 360.0) * kPi / 180.0;
  const double cphi = std::cos(phi), sphi = std::sin(phi);

  // F.6.5.1: (x1', y1').
  const double dx2 = (from.x - to.x) / 2, dy2 = (from.y - to.y) / 2;
  const double x1p = cphi * dx2 + sphi * dy2;
  const double y1p = -sphi * dx2 + cphi * dy2;

  // F.6.6: scale radii up if they cannot reach.
  const double lambda = (x1p * x1p) / (rx * rx) + (y1p * y1p) / (ry * ry);
  if (lambda > 1) {
    const double s = std::sqrt(lambda);
    rx *= s;
    ry *= s;
  }

  // F.6.5.2: (cx', cy').
  const double rx2 = rx * rx, ry2 = ry * ry;
  double num = rx2 * ry2 - rx2 * y1p * y1p - ry2 * x1p * x1p;
  const double den = rx2 * y1p * y1p + ry2 * x1p * x1p;
  if (num < 0) num = 0;  // rounding after the radii scale-up
  double coef = den > 0 ? std::sqrt(num / den) : 0;
  if (large_arc == sweep) coef = -coef;
  const double cxp = coef * (rx * y1p / ry);
  const double cyp = coef * -(ry * x1p / rx);

  // F.6.5.3: center.
  const double cx = cphi * cxp - sphi * cyp + (from.x + to.x) / 2;
  const double cy = sphi * cxp + cphi * cyp + (from.y + to.y) / 2;

  // F.6.5.5/6: start angle and sweep.
  const double ux = (x1p - cxp) / rx, uy = (y1p - cyp) / ry;
  const double vx = (-x1p - cxp) / rx, vy = (-y1p - cyp) / ry;
  const double theta1 = vector_angle(1, 0, ux, uy);
  double dtheta = vector_angle(ux, uy, vx, vy);
  if (!sweep && dtheta > 0) dtheta -= 2 * kPi;
  if (sweep && dtheta < 0) dtheta += 2 * kPi;
  if (!std::isfinite(dtheta) || !std::isfinite(cx) || !std::isfinite(cy)) {
    out.push_back(line_cubic(from, to));
    return;
  }

  // At most 90 degrees per cubic; the small tolerance keeps an exact quarter in one piece.
  const int n = std::max(1, static_cast<int>(std::ceil(std::fabs(dtheta) / (kPi / 2) - 1e-9)));
  const double step = dtheta / n;
  const double alpha = 4.0 / 3.0 * std::tan(step / 4);

  auto point = [&](double t) {
    const double ex = rx * std::cos(t), ey = ry * std::sin(t);
    return Vec2{cx + cphi * ex - sphi * ey, cy + sphi * ex + cphi * ey};
  };
  auto tangent = [&](double t) {
    const double ex = -rx * std::sin(t), ey = ry * std::cos(t);
    return Vec2{cphi * ex - sphi * ey, sphi * ex + cphi * ey};
  };

  Vec2 start = from;
  for (int i = 0; i < n; ++i) {
    const double t0 = theta1 + step * i;
    const double t1 = (i + 1 == n) ? theta1 + dtheta : theta1 + step * (i + 1);
    const Vec2 end = (i + 1 == n) ? to : point(t1);
    const Vec2 d0 = tangent(t0), d1 = tangent(t1);
    out.push_back(Cubic{start, start + alpha * d0, end - alpha * d1, end});
    start = end;
  }
}

}  // namespace aniclipart::svg
