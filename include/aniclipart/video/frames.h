// Frame sequences for the raster animation writers (GIF, WebP, MP4, PNG): checks, compositing over
// a background colour, and exact frame timing on an integer clock.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"

namespace aniclipart::video {

/// An opaque 8-bit sRGB colour (a background, as SVG writes it: #rrggbb).
struct Rgb8 {
  uint8_t r = 255, g = 255, b = 255;
  bool operator==(const Rgb8& o) const { return r == o.r && g == o.g && b == o.b; }
};

/// Checks a frame sequence before writing `path`: at least one frame, every frame the same positive
/// size with width·height·4 bytes. Throws Error(Usage) "<function>: <path>: <what is wrong>" otherwise.
void check_frames(const std::vector<imageio::ImageRgba8>& frames, const std::string& function,
                  const std::string& path);

/// Checks a frame rate: finite and > 0 (frames per second). Throws Error(Usage) otherwise.
void check_fps(double fps, const std::string& function);

/// Composites straight RGBA over an opaque background: out = a·c + (1−a)·bg per channel, rounded.
/// Returns width·height·3 bytes (RGB, row-major).
std::vector<uint8_t> composite_over(const imageio::ImageRgba8& frame, Rgb8 background);

/// Frame boundaries on an integer clock with `units_per_second` ticks: n+1 values, boundary i =
/// round(i·units_per_second / fps). Frame i lasts boundary[i+1] − boundary[i] ticks, so the rounding
/// error never accumulates and the total is exact to one tick (8 fps in centiseconds: 0 13 25 38 50 …,
/// durations 13 12 13 12).
std::vector<int64_t> frame_boundaries(int n, double fps, int64_t units_per_second);

}  // namespace aniclipart::video
