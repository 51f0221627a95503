#include "frame_values.h"

#include <charconv>

namespace aniclipart::vector_anim::detail {

svg::Scene rounded_points(const svg::Scene& scene, int decimals) {
  svg::Scene s = scene;
  if (decimals < 0) return s;
  for (svg::Path& p : s.paths)
    for (svg::Contour& c : p.contours)
      for (svg::Vec2& v : c.points) v = {round_to(v.x, decimals), round_to(v.y, decimals)};
  return s;
}

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v == 0 ? 0.0 : v);
  return std::string(buf, r.ptr);
}

AffineParts decompose(const svg::Affine& m) {
  // [a c; b d] = R(θ) · [r11 r12; 0 r22], and [r11 r12; 0 r22] = skewX(φ) · scale(r11, r22) with
  // tan φ = r12 / r22.
  AffineParts p;
  p.tx = m.e;
  p.ty = m.f;
  const double r11 = std::hypot(m.a, m.b);
  const double theta = std::atan2(m.b, m.a);
  const double r12 = (m.a * m.c + m.b * m.d) / r11;
  const double r22 = m.det() / r11;
  p.angle_deg = theta * 180 / M_PI;
  p.skew_deg = std::atan(r12 / r22) * 180 / M_PI;
  p.sx = r11;
  p.sy = r22;
  return p;
}

svg::Affine compose(const AffineParts& p) {
  const double t = p.angle_deg * M_PI / 180, k = std::tan(p.skew_deg * M_PI / 180);
  const svg::Affine rot{std::cos(t), std::sin(t), -std::sin(t), std::cos(t), 0, 0};
  const svg::Affine skew{1, 0, k, 1, 0, 0};
  return svg::Affine::translate(p.tx, p.ty) * rot * skew * svg::Affine::scale(p.sx, p.sy);
}

}  // namespace aniclipart::vector_anim::detail
