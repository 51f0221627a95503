#include "paint_kernel.h"

#include <cmath>

#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {
namespace {

void premultiply(const svg::Rgba& c, float opacity, float out[4]) {
  const float a = c.a * opacity;
  out[0] = c.r * a;
  out[1] = c.g * a;
  out[2] = c.b * a;
  out[3] = a;
}

int spread_of(svg::Spread s) {
  switch (s) {
    case svg::Spread::Pad: return PaintParams::Pad;
    case svg::Spread::Reflect: return PaintParams::Reflect;
    case svg::Spread::Repeat: return PaintParams::Repeat;
  }
  return PaintParams::Pad;
}

}  // namespace

PaintSampler make_paint_sampler(const svg::Paint& paint, const svg::Affine& view) {
  PaintSampler s;
  PaintParams& p = s.params;
  p.opacity = paint.opacity;
  if (paint.kind == svg::Paint::Kind::Solid) {
    premultiply(paint.color, paint.opacity, p.solid);
    return s;
  }
  const svg::Gradient& g = paint.gradient;
  const svg::Affine to_out = view * g.to_canvas;
  const svg::Rgba last = g.stops.empty() ? svg::Rgba{0, 0, 0, 0} : g.stops.back().color;
  premultiply(last, paint.opacity, p.solid);
  p.kind = PaintParams::Last;
  if (g.stops.empty() || !(std::fabs(to_out.det()) > 1e-300)) return s;
  if (g.stops.size() == 1) return s;  // one stop: a solid colour
  const svg::Affine inv = to_out.inverse();
  const double m[6] = {inv.a, inv.b, inv.c, inv.d, inv.e, inv.f};
  for (int i = 0; i < 6; ++i) p.inv[i] = m[i];
  p.spread = spread_of(g.spread);
  for (const auto& st : g.stops) {
    s.offsets.push_back(static_cast<float>(st.offset));
    s.colors.insert(s.colors.end(), {st.color.r, st.color.g, st.color.b, st.color.a});
  }
  p.stop_first = 0;
  p.stop_count = static_cast<int>(g.stops.size());
  if (g.type == svg::Gradient::Type::Linear) {
    const svg::Vec2 d = g.p1 - g.p0;
    const double l2 = svg::dot(d, d);
    if (!(l2 > 0)) return s;  // zero-length vector: the last stop's colour
    p.kind = PaintParams::Linear;
    p.p0x = g.p0.x, p.p0y = g.p0.y;
    p.dx = (1.0 / l2) * d.x, p.dy = (1.0 / l2) * d.y;
  } else {
    if (!(g.radius > 0)) return s;
    p.kind = PaintParams::Radial;
    p.fx = g.focal.x, p.fy = g.focal.y;
    p.fr = g.focal_radius;
    p.cdx = g.center.x - g.focal.x, p.cdy = g.center.y - g.focal.y;
    p.dr = g.radius - g.focal_radius;
    p.a = p.cdx * p.cdx + p.cdy * p.cdy - p.dr * p.dr;
  }
  return s;
}

}  // namespace aniclipart::raster
