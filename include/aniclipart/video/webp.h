// Animated WebP output (libwebp's WebPAnimEncoder).
#pragma once

#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"

namespace aniclipart::video {

struct WebpOptions {
  double fps = 8;         ///< frames per second (> 0); timestamps are whole milliseconds, error not accumulated
  int loop = 0;           ///< how many times the animation plays; 0 = forever
  bool lossless = true;   ///< lossless (exact RGBA) or lossy VP8 with a separate alpha plane
  float quality = 80;     ///< lossy: 0–100 (higher = better); lossless: compression effort 0–100
  int method = 4;         ///< speed/size trade-off 0 (fast) – 6 (small)
};

/// Writes `frames` (straight RGBA, all the same size, at most 16383 per side) as an animated WebP at
/// `path`, atomically. Alpha is kept; lossless decodes to exactly the input RGBA wherever alpha > 0
/// (the colour under fully transparent pixels is not kept). libwebp merges identical consecutive frames into one longer frame. Throws Error(Usage)
/// for no frames, mixed sizes, fps ≤ 0, loop < 0, quality outside 0–100; Error(BadInput) naming
/// `path` if it cannot be written.
void write_webp(const std::string& path, const std::vector<imageio::ImageRgba8>& frames, const WebpOptions& options);

}  // namespace aniclipart::video
