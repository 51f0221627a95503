// The textured-mesh warp's forward on plain arrays, without LibTorch (playback and export of
// bitmap clipart): raster::warp_texture's CPU kernel and values, float32, no gradient.
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/raster/render_rgba.h"
#include "aniclipart/raster/warp_texture_options.h"

namespace aniclipart::raster {

/// Straight 8-bit RGBA (width × height × 4 bytes, as PNG files store it) → premultiplied float
/// RGBA: texture_from_straight_rgba8's values (computed in float64, stored as float32).
RgbaImage premultiplied_texture(const uint8_t* rgba8, int width, int height);

/// Warps `texture` (premultiplied) through the mesh once per frame, as raster::warp_texture does
/// (same coverage, fill rule and bilinear sampling).
///  rest_vertices: #V by 2 canvas pixels (row-major), faces: #T by 3 vertex indices,
///  frame_vertices: per frame #V by 2 deformed vertices, canvas pixels.
/// Returns one premultiplied image of options.width × options.height per frame. Throws
/// aniclipart::Error(Usage) for bad sizes, options or indices (warp_texture's checks).
std::vector<RgbaImage> warp_texture_frames(const RgbaImage& texture, const std::vector<double>& rest_vertices,
                                           const std::vector<int64_t>& faces,
                                           const std::vector<std::vector<double>>& frame_vertices,
                                           const WarpTextureOptions& options);

}  // namespace aniclipart::raster
