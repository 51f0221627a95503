// Paint sampling at a pixel centre: solid colours, linear/radial gradients with pad, reflect and
// repeat spreads, and pictures (SVG <image>). Gradient colours are interpolated in straight sRGB
// between stops and returned premultiplied; pictures are sampled bilinearly in premultiplied alpha.
// Also the two compositing steps (paint over, close a group) the CPU and device kernels share.
//
// PaintParams + sample_paint are framework-free plain data and math, shared by the CPU kernels and
// the CUDA ones (the stop table lives in separate arrays so the struct can be copied to a device);
// PaintSampler is the host-side owner of one paint with its stops.
#pragma once

#include <cmath>
#include <vector>

#include "coverage_kernel.h"  // ANICLIPART_HD

namespace aniclipart::svg {
struct Paint;
struct Affine;
}  // namespace aniclipart::svg

namespace aniclipart::raster {

/// One prepared paint, in output pixels. Plain data: copyable to a device as is.
struct PaintParams {
  enum Kind : int { Solid = 0, Linear = 1, Radial = 2, Last = 3, Image = 4 };
  enum Spread : int { Pad = 0, Reflect = 1, Repeat = 2 };
  int kind = Solid;
  int spread = Pad;
  float solid[4] = {0, 0, 0, 0};  ///< premultiplied, Solid and Last (degenerate gradients)
  double inv[6] = {1, 0, 0, 1, 0, 0};  ///< output pixels → gradient space / texel space (SVG a b c d e f)
  double p0x = 0, p0y = 0, dx = 0, dy = 0;  ///< linear: start and (end − start) / |end − start|²
  double fx = 0, fy = 0, cdx = 0, cdy = 0;  ///< radial: focal point and (centre − focal)
  double fr = 0, dr = 0, a = 0;            ///< radial: focal radius, r − fr, |cd|² − dr²
  int stop_first = 0, stop_count = 0;      ///< the paint's stops in the stop table (Image: its texels
                                           ///< in the colour table, premultiplied, row-major)
  int tex_w = 0, tex_h = 0;                ///< Image: texels per row and rows
  int smooth = 1;                          ///< Image: 1 bilinear, 0 nearest texel
  float opacity = 1;                        ///< multiplies alpha
};

/// A picture's premultiplied colour at texel-space point (u, v) (texel (i, j) centred at
/// (i + ½, j + ½)), bilinear or nearest, the edge texels extended outwards.
ANICLIPART_HD inline void sample_texels(const float* texels, int w, int h, bool smooth, double u, double v,
                                        float out[4]) {
  auto clampi = [](int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); };
  if (u != u) u = 0;  // NaN (a degenerate map): any texel, never an out-of-range index
  if (v != v) v = 0;
  if (!smooth) {
    const double fu = std::floor(u), fv = std::floor(v);
    const int i = clampi(fu < -1e9 ? -1 : (fu > 1e9 ? w : static_cast<int>(fu)), w);
    const int j = clampi(fv < -1e9 ? -1 : (fv > 1e9 ? h : static_cast<int>(fv)), h);
    const float* t = texels + 4 * (static_cast<long long>(j) * w + i);
    for (int c = 0; c < 4; ++c) out[c] = t[c];
    return;
  }
  double x = u - 0.5, y = v - 0.5;
  x = x < -1 ? -1 : (x > w ? w : x);
  y = y < -1 ? -1 : (y > h ? h : y);
  const double x0 = std::floor(x), y0 = std::floor(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const int i0 = clampi(static_cast<int>(x0), w), i1 = clampi(static_cast<int>(x0) + 1, w);
  const int j0 = clampi(static_cast<int>(y0), h), j1 = clampi(static_cast<int>(y0) + 1, h);
  const float* t00 = texels + 4 * (static_cast<long long>(j0) * w + i0);
  const float* t10 = texels + 4 * (static_cast<long long>(j0) * w + i1);
  const float* t01 = texels + 4 * (static_cast<long long>(j1) * w + i0);
  const float* t11 = texels + 4 * (static_cast<long long>(j1) * w + i1);
  for (int c = 0; c < 4; ++c)
    out[c] = (t00[c] * (1 - ax) + t10[c] * ax) * (1 - ay) + (t01[c] * (1 - ax) + t11[c] * ax) * ay;
}

/// Premultiplied RGBA of `p` at output pixel coordinates (px, py) (pixel centres are at +0.5).
/// offsets: the stop table's offsets, colors: its straight RGBA (4 per stop); `p` reads
/// stops [stop_first, stop_first + stop_count).
ANICLIPART_HD inline void sample_paint(const PaintParams& p, const float* offsets, const float* colors, double px,
                                       double py, float out[4]) {
  if (p.kind == PaintParams::Solid || p.kind == PaintParams::Last) {
    for (int i = 0; i < 4; ++i) out[i] = p.solid[i];
    return;
  }
  const double qx = p.inv[0] * px + p.inv[2] * py + p.inv[4], qy = p.inv[1] * px + p.inv[3] * py + p.inv[5];
  if (p.kind == PaintParams::Image) {
    sample_texels(colors + 4 * static_cast<long long>(p.stop_first), p.tex_w, p.tex_h, p.smooth != 0, qx, qy, out);
    for (int i = 0; i < 4; ++i) out[i] *= p.opacity;
    return;
  }
  double t;
  if (p.kind == PaintParams::Linear) {
    t = (qx - p.p0x) * p.dx + (qy - p.p0y) * p.dy;
  } else {
    // Solve |q − (f + t·cd)| = fr + t·dr for the largest t with a non-negative radius.
    const double pdx = qx - p.fx, pdy = qy - p.fy;
    const double b = pdx * p.cdx + pdy * p.cdy + p.fr * p.dr, c = pdx * pdx + pdy * pdy - p.fr * p.fr;
    if (std::fabs(p.a) < 1e-12) {
      t = b != 0 ? c / (2 * b) : 0;
    } else {
      const double disc = b * b - p.a * c;
      if (disc < 0) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return;
      }
      const double sq = std::sqrt(disc);
      const double roots[2] = {(b + sq) / p.a, (b - sq) / p.a};
      bool found = false;
      t = 0;
      for (double r : roots) {
        if (p.fr + r * p.dr >= 0 && (!found || r > t)) {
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
  if (p.spread == PaintParams::Pad) {
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
  } else if (p.spread == PaintParams::Repeat) {
    t = t - std::floor(t);
  } else {
    const double m = t - 2 * std::floor(t / 2);
    t = m > 1 ? 2 - m : m;
  }
  const float u = static_cast<float>(t);
  const float* off = offsets + p.stop_first;
  const float* col = colors + 4 * p.stop_first;
  const int n = p.stop_count;
  float c[4];
  if (u <= off[0]) {
    for (int i = 0; i < 4; ++i) c[i] = col[i];
  } else if (u >= off[n - 1]) {
    for (int i = 0; i < 4; ++i) c[i] = col[4 * (n - 1) + i];
  } else {
    int k = 1;
    while (k < n && off[k] < u) ++k;
    const float o0 = off[k - 1], o1 = off[k];
    const float w = o1 > o0 ? (u - o0) / (o1 - o0) : 1.0f;
    for (int i = 0; i < 4; ++i) c[i] = col[4 * (k - 1) + i] * (1 - w) + col[4 * k + i] * w;
  }
  const float a_out = c[3] * p.opacity;
  out[0] = c[0] * a_out;
  out[1] = c[1] * a_out;
  out[2] = c[2] * a_out;
  out[3] = a_out;
}

/// Premultiplied colour k of a layer at pixel (x, y) from its colour parameters c (straight RGBA,
/// alpha including opacities): c premultiplied for a solid layer; for a gradient or picture layer
/// (`gradient` non-null, opacity 1) the paint times c_α, with q receiving the paint colour itself.
template <typename T>
ANICLIPART_HD inline void layer_paint(const T* c, const PaintParams* gradient, const float* offsets,
                                      const float* colors, int x, int y, T k[4], T q[4]) {
  if (!gradient) {
    k[0] = c[0] * c[3], k[1] = c[1] * c[3], k[2] = c[2] * c[3], k[3] = c[3];
    return;
  }
  float g[4];
  sample_paint(*gradient, offsets, colors, x + 0.5, y + 0.5, g);
  for (int i = 0; i < 4; ++i) {
    q[i] = T(g[i]);
    k[i] = T(g[i]) * c[3];
  }
}

/// Compositing, premultiplied RGBA: paints colour k with coverage α over dst,
/// dst ← α·k + (1 − α·k_α)·dst.
template <typename T>
ANICLIPART_HD inline void paint_over(const T k[4], T alpha, T dst[4]) {
  const T keep = T(1) - alpha * k[3];
  for (int c = 0; c < 4; ++c) dst[c] = alpha * k[c] + keep * dst[c];
}

/// Compositing: closes an opacity group, parent ← op·child + (1 − op·child_α)·parent.
template <typename T>
ANICLIPART_HD inline void close_group(const T child[4], T parent[4], T op) {
  const T k = T(1) - op * child[3];
  for (int c = 0; c < 4; ++c) parent[c] = op * child[c] + k * parent[c];
}

/// Group roles in the kernels' tables (svg::OpacityGroup::Role as an int).
enum GroupRole : int { kContentGroup = 0, kAlphaMaskGroup = 1, kLuminanceMaskGroup = 2 };

/// The value a closed mask group's premultiplied buffer gives its parent: alpha, or luminance
/// 0.2125 R + 0.7154 G + 0.0721 B of the premultiplied colour (as librsvg and resvg).
template <typename T>
ANICLIPART_HD inline T mask_value(const T px[4], int role) {
  return role == kAlphaMaskGroup ? px[3] : T(0.2125) * px[0] + T(0.7154) * px[1] + T(0.0721) * px[2];
}

/// ∂(mask_value)/∂px times g, into out[4].
template <typename T>
ANICLIPART_HD inline void mask_value_grad(int role, T g, T out[4]) {
  if (role == kAlphaMaskGroup) {
    out[0] = out[1] = out[2] = T(0);
    out[3] = g;
  } else {
    out[0] = T(0.2125) * g, out[1] = T(0.7154) * g, out[2] = T(0.0721) * g, out[3] = T(0);
  }
}

/// A closing group's factor at one pixel: its opacity, times its mask's value there when it has
/// a mask (`own_mask`, 0 where the mask group never opened: an empty mask hides everything).
template <typename T>
ANICLIPART_HD inline T group_factor(T opacity, bool has_mask, T own_mask) {
  return has_mask ? opacity * own_mask : opacity;
}

/// A paint prepared for sampling in output pixels, owning its stops (host side).
struct PaintSampler {
  PaintParams params;
  std::vector<float> offsets;  ///< stop offsets
  std::vector<float> colors;   ///< straight RGBA per stop, 4 per stop

  /// Premultiplied RGBA at output pixel coordinates (px, py) (pixel centres are at +0.5).
  void sample(double px, double py, float out[4]) const {
    sample_paint(params, offsets.data(), colors.data(), px, py, out);
  }
};

/// Prepares `paint` (which must be visible) for output space reached by `view`. A picture drawn
/// at less than half a texel per output pixel is first reduced by an integer box filter (so that
/// sampling does not alias and the table stays near the output's size).
PaintSampler make_paint_sampler(const svg::Paint& paint, const svg::Affine& view);

}  // namespace aniclipart::raster
