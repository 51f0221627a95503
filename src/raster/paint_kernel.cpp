#include "paint_kernel.h"

#include <algorithm>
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

// A picture's premultiplied float texels, box-reduced by `k` (≥ 1) in each direction.
void picture_texels(const svg::Picture& pic, int k, std::vector<float>& out, int& w, int& h) {
  w = (pic.width + k - 1) / k, h = (pic.height + k - 1) / k;
  out.assign(static_cast<size_t>(w) * h * 4, 0.f);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      double acc[4] = {0, 0, 0, 0};
      int n = 0;
      for (int y = j * k; y < std::min(pic.height, (j + 1) * k); ++y)
        for (int x = i * k; x < std::min(pic.width, (i + 1) * k); ++x, ++n) {
          const uint8_t* t = pic.rgba.data() + (static_cast<size_t>(y) * pic.width + x) * 4;
          const double a = t[3] / 255.0;
          acc[0] += t[0] / 255.0 * a, acc[1] += t[1] / 255.0 * a, acc[2] += t[2] / 255.0 * a, acc[3] += a;
        }
      float* o = out.data() + (static_cast<size_t>(j) * w + i) * 4;
      for (int c = 0; c < 4; ++c) o[c] = static_cast<float>(acc[c] / n);
    }
}

void prepare_image(const svg::ImagePaint& im, const svg::Affine& view, PaintSampler& s) {
  PaintParams& p = s.params;
  const svg::Affine to_out = view * im.to_canvas;
  p.kind = PaintParams::Last;  // transparent unless the picture is usable
  if (!im.picture || im.picture->width <= 0 || im.picture->height <= 0 ||
      im.picture->rgba.size() != static_cast<size_t>(im.picture->width) * im.picture->height * 4 ||
      !(std::fabs(to_out.det()) > 1e-300))
    return;
  // Output pixels per texel along the picture's shorter footprint axis.
  const double sx = std::hypot(to_out.a, to_out.b), sy = std::hypot(to_out.c, to_out.d);
  const double per_texel = std::min(sx, sy);
  int k = 1;
  if (im.smooth && per_texel < 0.5) k = static_cast<int>(std::min(1.0 / per_texel, 1e6));
  k = std::max(1, std::min(k, std::max(im.picture->width, im.picture->height)));
  picture_texels(*im.picture, k, s.colors, p.tex_w, p.tex_h);
  const svg::Affine inv = (svg::Affine::scale(1.0 / k, 1.0 / k) * to_out.inverse());
  const double m[6] = {inv.a, inv.b, inv.c, inv.d, inv.e, inv.f};
  for (int i = 0; i < 6; ++i) p.inv[i] = m[i];
  p.kind = PaintParams::Image;
  p.smooth = im.smooth ? 1 : 0;
  p.stop_first = 0;
  p.stop_count = 0;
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
  if (paint.kind == svg::Paint::Kind::Image) {
    prepare_image(paint.image, view, s);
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
