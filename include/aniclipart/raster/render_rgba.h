// The plain renderer without LibTorch: what `aniclipart render` uses (raster::render_scene is the
// same kernels behind a tensor).
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/raster/render_options.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// An image of premultiplied float RGBA in [0, 1], rows top to bottom.
struct RgbaImage {
  int width = 0, height = 0;
  std::vector<float> pixels;  ///< height × width × 4
};

/// Renders the scene (the same kernels and the same values as raster::render_scene, bit for bit).
/// Throws aniclipart::Error(Usage) if the size is not positive or above 16384 per side.
RgbaImage render_scene_rgba(const svg::Scene& scene, const RenderOptions& options);

/// Premultiplied float RGBA (n pixels) → straight 8-bit RGBA (un-premultiplied, rounded to nearest).
void straight_rgba8(const float* premultiplied, int64_t n, uint8_t* out);

/// The whole image as straight 8-bit RGBA, height × width × 4 bytes.
std::vector<uint8_t> to_straight_rgba8(const RgbaImage& image);

}  // namespace aniclipart::raster
