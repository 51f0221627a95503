#include "aniclipart/video/frames.h"

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::video {

void check_frames(const std::vector<imageio::ImageRgba8>& frames, const std::string& function,
                  const std::string& path) {
  const std::string where = function + ": " + path + ": ";
  if (frames.empty()) throw usage_error(where + "no frames to write");
  const int w = frames[0].width, h = frames[0].height;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    if (f.width <= 0 || f.height <= 0)
      throw usage_error(str_cat(where, "frame ", i, " has an empty size ", f.width, "x", f.height));
    if (f.width != w || f.height != h)
      throw usage_error(str_cat(where, "frame ", i, " is ", f.width, "x", f.height, " but frame 0 is ", w, "x", h,
                                " (all frames must have the same size)"));
    if (f.pixels.size() != static_cast<size_t>(w) * h * 4)
      throw usage_error(str_cat(where, "frame ", i, " has ", f.pixels.size(), " bytes, expected ",
                                static_cast<size_t>(w) * h * 4, " (", w, "x", h, " RGBA)"));
  }
}

void check_fps(double fps, const std::string& function) {
  if (!std::isfinite(fps) || fps <= 0) throw usage_error(str_cat(function, ": fps must be > 0, got ", fps));
}

std::vector<uint8_t> composite_over(const imageio::ImageRgba8& frame, Rgb8 bg) {
  const size_t n = static_cast<size_t>(frame.width) * frame.height;
  std::vector<uint8_t> out(n * 3);
  const uint8_t* p = frame.pixels.data();
  const int bgc[3] = {bg.r, bg.g, bg.b};
  for (size_t i = 0; i < n; ++i) {
    const int a = p[4 * i + 3];
    for (int c = 0; c < 3; ++c) {
      // (a·c + (255−a)·bg) / 255, rounded to nearest.
      const int v = a * p[4 * i + c] + (255 - a) * bgc[c];
      out[3 * i + c] = static_cast<uint8_t>((v + 127) / 255);
    }
  }
  return out;
}

std::vector<int64_t> frame_boundaries(int n, double fps, int64_t units_per_second) {
  check_fps(fps, "frame_boundaries");
  std::vector<int64_t> b(static_cast<size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) b[i] = std::llround(static_cast<double>(i) * units_per_second / fps);
  return b;
}

}  // namespace aniclipart::video
