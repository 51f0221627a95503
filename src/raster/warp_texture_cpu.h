// CPU kernels of raster::warp_texture: forward and backward side by side, parallel over
// (frame, band of 16 output rows) with raster::parallel_for (LibTorch's pool under LibTorch).
// Raw pointers only; all arrays contiguous. Part of raster_core (no LibTorch).
#pragma once

#include <cstdint>

#include "aniclipart/raster/warp_texture_options.h"

namespace aniclipart::raster {

/// Throws aniclipart::Error(Usage) unless the output size is 1..16384 per side, the scales are
/// positive and the texture offset finite (shared by warp_texture and warp_texture_frames).
void check_warp_options(const WarpTextureOptions& options);

/// Sizes shared by the forward and backward kernels.
struct WarpGrid {
  int width = 0, height = 0;   ///< output pixels
  double output_scale = 1;     ///< output pixels per canvas pixel
  int tex_width = 0, tex_height = 0;
  int64_t vertex_count = 0, face_count = 0, frames = 0;
};

/// Forward. texture [Ht, Wt, 4], rest_uv [V, 2] (texture points of the rest vertices, texels),
/// faces [T, 3], vertices [F, V, 2] (canvas px); writes out [F, H, W, 4] and ids [F, H, W] (the
/// triangle of each pixel, −1 for none).
template <typename T>
void warp_texture_forward_cpu(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                              const T* vertices, T* out, int32_t* ids);

/// Backward. Given grad_out [F, H, W, 4] and the forward's ids, writes ∂L/∂vertices into
/// grad_vertices [F, V, 2] (canvas px; may be null) and ∂L/∂texture into grad_texture [Ht, Wt, 4]
/// (may be null). Both are overwritten, not accumulated.
template <typename T>
void warp_texture_backward_cpu(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                               const T* vertices, const int32_t* ids, const T* grad_out, T* grad_vertices,
                               T* grad_texture);

}  // namespace aniclipart::raster
