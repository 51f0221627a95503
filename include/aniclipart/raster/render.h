// Forward rasterization of an svg::Scene: exact box-filter (area) coverage of the flattened cubic
// contours, nonzero and evenodd fills, strokes, solid and gradient paints, opacity groups,
// premultiplied source-over compositing. Multi-threaded on the CPU (LibTorch's intra-op pool).
#pragma once

#include <ATen/core/Tensor.h>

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

/// Renders the scene. Returns [H, W, 4] float32 premultiplied RGBA in [0, 1], CPU, contiguous.
/// Throws aniclipart::Error(Usage) if the size is not positive or absurdly large (> 16384 per side).
at::Tensor render_scene(const svg::Scene& scene, const RenderOptions& options);

/// Converts premultiplied float RGBA [H, W, 4] to straight 8-bit RGBA [H, W, 4] uint8
/// (un-premultiplied, rounded to nearest), as PNG files store it.
at::Tensor to_straight_rgba8(const at::Tensor& premultiplied);

}  // namespace aniclipart::raster
