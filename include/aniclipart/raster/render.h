// Forward rasterization of an svg::Scene: exact box-filter (area) coverage of the flattened cubic
// contours, nonzero and evenodd fills, strokes, solid and gradient paints, opacity groups,
// premultiplied source-over compositing. Multi-threaded on the CPU (LibTorch's intra-op pool).
#pragma once

#include <ATen/core/Tensor.h>

#include "aniclipart/raster/render_options.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// Makes the CPU kernels run on LibTorch's intra-op threads (called by render_scene and rasterize).
void use_aten_threads();

/// Renders the scene. Returns [H, W, 4] float32 premultiplied RGBA in [0, 1], CPU, contiguous.
/// Throws aniclipart::Error(Usage) if the size is not positive or absurdly large (> 16384 per side).
at::Tensor render_scene(const svg::Scene& scene, const RenderOptions& options);

/// Converts premultiplied float RGBA [H, W, 4] to straight 8-bit RGBA [H, W, 4] uint8
/// (un-premultiplied, rounded to nearest), as PNG files store it.
at::Tensor to_straight_rgba8(const at::Tensor& premultiplied);

}  // namespace aniclipart::raster
