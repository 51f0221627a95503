// Animated GIF output (giflib).
#pragma once

#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"
#include "aniclipart/video/frames.h"
#include "aniclipart/video/palette.h"

namespace aniclipart::video {

/// Where the GIF's colours come from.
enum class GifPalette {
  Global,    ///< one palette over all frames (default): no colour flicker between frames, smaller file
  PerFrame,  ///< a local palette per frame: better colours when frames differ a lot
};

struct GifOptions {
  double fps = 8;            ///< frames per second, 0 < fps ≤ 50 (browsers play delays under 2 cs as 10 cs)
  int loop = 0;              ///< how many times the animation plays; 0 = forever
  bool transparent = false;  ///< 1-bit transparency: alpha < 128 is transparent, the rest is composited
                             ///< over `background` (a matte); false: every pixel over `background`
  Rgb8 background{255, 255, 255};
  Dither dither = Dither::FloydSteinberg;  ///< only used when the frames have more colours than fit
  GifPalette palette = GifPalette::Global;
};

/// Writes `frames` (straight RGBA, all the same size) as an animated GIF89a at `path`, atomically.
/// Frame delays are whole centiseconds with the rounding error carried over (frame_boundaries), so
/// the total duration is exact to 1 cs; loop > 1 or 0 writes a NETSCAPE2.0 extension (count loop−1,
/// or 0 = forever). Throws Error(Usage) for no frames, mixed sizes, fps ≤ 0 or > 50, loop < 0;
/// Error(BadInput) naming `path` if it cannot be written.
void write_gif(const std::string& path, const std::vector<imageio::ImageRgba8>& frames, const GifOptions& options);

}  // namespace aniclipart::video
