// Paint sampling at a pixel centre: solid colours and linear/radial gradients with pad, reflect and
// repeat spreads. Colours are interpolated in straight sRGB between stops and returned premultiplied.
#pragma once

#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// A paint prepared for sampling in output pixels.
struct PaintSampler {
  enum class Kind { Solid, Linear, Radial, Last } kind = Kind::Solid;
  float solid[4] = {0, 0, 0, 0};  ///< premultiplied, Solid and Last (degenerate gradients)
  svg::Affine inv;                ///< output pixels → gradient space
  svg::Vec2 p0, d;                ///< linear: start and (end − start) / |end − start|²
  svg::Vec2 focal, cd;            ///< radial: focal point and (centre − focal)
  double fr = 0, dr = 0, a = 0;   ///< radial: focal radius, r − fr, |cd|² − dr²
  svg::Spread spread = svg::Spread::Pad;
  std::vector<float> offsets;     ///< stop offsets
  std::vector<float> colors;      ///< straight RGBA per stop, 4 per stop
  float opacity = 1;              ///< multiplies alpha

  /// Premultiplied RGBA at output pixel coordinates (px, py) (pixel centres are at +0.5).
  void sample(double px, double py, float out[4]) const;
};

/// Prepares `paint` (which must be visible) for output space reached by `view`.
PaintSampler make_paint_sampler(const svg::Paint& paint, const svg::Affine& view);

}  // namespace aniclipart::raster
