#include "paint_kernel.h"

#include <algorithm>
#include <cmath>

namespace aniclipart::raster {
namespace {

void premultiply(const svg::Rgba& c, float opacity, float out[4]) {
  const float a = c.a * opacity;
  out[0] = c.r * a;
  out[1] = c.g * a;
  out[2] = c.b * a;
  out[3] = a;
}

double apply_spread(double t, svg::Spread s) {
  switch (s) {
    case svg::Spread::Pad:
      return std::clamp(t, 0.0, 1.0);
    case svg::Spread::Repeat:
      return t - std::floor(t);
    case svg::Spread::Reflect: {
      const double m = t - 2 * std::floor(t / 2);
      return m > 1 ? 2 - m : m;
    }
  }
  return t;
}

}  // namespace

PaintSampler make_paint_sampler(const svg::Paint& paint, const svg::Affine& view) {
  PaintSampler s;
  s.opacity = paint.opacity;
  if (paint.kind == svg::Paint::Kind::Solid) {
    premultiply(paint.color, paint.opacity, s.solid);
    return s;
  }
  const svg::Gradient& g = paint.gradient;
  const svg::Affine to_out = view * g.to_canvas;
  const svg::Rgba last = g.stops.empty() ? svg::Rgba{0, 0, 0, 0} : g.stops.back().color;
  premultiply(last, paint.opacity, s.solid);
  s.kind = PaintSampler::Kind::Last;
  if (g.stops.empty() || !(std::fabs(to_out.det()) > 1e-300)) return s;
  if (g.stops.size() == 1) return s;  // one stop: a solid colour
  s.inv = to_out.inverse();
  s.spread = g.spread;
  for (const auto& st : g.stops) {
    s.offsets.push_back(static_cast<float>(st.offset));
    s.colors.insert(s.colors.end(), {st.color.r, st.color.g, st.color.b, st.color.a});
  }
  if (g.type == svg::Gradient::Type::Linear) {
    const svg::Vec2 d = g.p1 - g.p0;
    const double l2 = svg::dot(d, d);
    if (!(l2 > 0)) return s;  // zero-length vector: the last stop's colour
    s.kind = PaintSampler::Kind::Linear;
    s.p0 = g.p0;
    s.d = (1.0 / l2) * d;
  } else {
    if (!(g.radius > 0)) return s;
    s.kind = PaintSampler::Kind::Radial;
    s.focal = g.focal;
    s.fr = g.focal_radius;
    s.cd = g.center - g.focal;
    s.dr = g.radius - g.focal_radius;
    s.a = svg::dot(s.cd, s.cd) - s.dr * s.dr;
  }
  return s;
}

void PaintSampler::sample(double px, double py, float out[4]) const {
  if (kind == Kind::Solid || kind == Kind::Last) {
    std::copy(solid, solid + 4, out);
    return;
  }
  const svg::Vec2 q = inv.apply({px, py});
  double t;
  if (kind == Kind::Linear) {
    t = svg::dot(q - p0, d);
  } else {
    // Solve |q − (f + t·cd)| = fr + t·dr for the largest t with a non-negative radius.
    const svg::Vec2 pd = q - focal;
    const double b = svg::dot(pd, cd) + fr * dr, c = svg::dot(pd, pd) - fr * fr;
    if (std::fabs(a) < 1e-12) {
      t = b != 0 ? c / (2 * b) : 0;
    } else {
      const double disc = b * b - a * c;
      if (disc < 0) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return;
      }
      const double sq = std::sqrt(disc);
      const double roots[2] = {(b + sq) / a, (b - sq) / a};
      bool found = false;
      t = 0;
      for (double r : roots) {
        if (fr + r * dr >= 0 && (!found || r > t)) {
          t = r;
          found = true;
        }
      }
      if (!found) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return;
      }
    }
  }
  const float u = static_cast<float>(apply_spread(t, spread));
  const size_t n = offsets.size();
  float c[4];
  if (u <= offsets[0]) {
    std::copy(&colors[0], &colors[0] + 4, c);
  } else if (u >= offsets[n - 1]) {
    std::copy(&colors[4 * (n - 1)], &colors[4 * (n - 1)] + 4, c);
  } else {
    size_t k = 1;
    while (k < n && offsets[k] < u) ++k;
    const float o0 = offsets[k - 1], o1 = offsets[k];
    const float w = o1 > o0 ? (u - o0) / (o1 - o0) : 1.0f;
    for (int i = 0; i < 4; ++i) c[i] = colors[4 * (k - 1) + i] * (1 - w) + colors[4 * k + i] * w;
  }
  const float a_out = c[3] * opacity;
  out[0] = c[0] * a_out;
  out[1] = c[1] * a_out;
  out[2] = c[2] * a_out;
  out[3] = a_out;
}

}  // namespace aniclipart::raster
