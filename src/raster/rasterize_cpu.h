// CPU kernels of raster::rasterize, one frame at a time: forward and backward side by side.
#pragma once

#include "aniclipart/raster/layout.h"

namespace aniclipart::raster {

/// Renders one frame. points: [N, 2], colors: [L, 4] straight RGBA, out: [H, W, 4] premultiplied.
template <typename T>
void rasterize_forward_cpu(const RasterLayout& layout, const T* points, const T* colors, T* out);

/// Backward of one frame: given grad_out [H, W, 4], adds ∂L/∂points into grad_points [N, 2] and
/// ∂L/∂colors into grad_colors [L, 4] (both accumulate; the caller zeroes them).
template <typename T>
void rasterize_backward_cpu(const RasterLayout& layout, const T* points, const T* colors, const T* grad_out,
                            T* grad_points, T* grad_colors);

}  // namespace aniclipart::raster
