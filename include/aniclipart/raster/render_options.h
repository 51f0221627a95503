// How a scene is mapped onto a pixel grid for rendering (no LibTorch).
#pragma once

#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// How to map a scene onto a pixel grid.
struct RenderOptions {
  int width = 0, height = 0;             ///< output size in pixels (> 0)
  svg::Affine view;                       ///< scene (canvas pixels) → output pixels
  svg::Rgba background{0, 0, 0, 0};       ///< straight RGBA painted under the scene (transparent default)
  double tolerance = 0.02;                ///< max distance in output pixels between a curve and its flattening
};

/// Options that show `scene` at its own size, or scaled to `width`×`height` (non-uniformly, as
/// rsvg-convert does when both are given).
RenderOptions fit_options(const svg::Scene& scene, int width, int height);

}  // namespace aniclipart::raster
