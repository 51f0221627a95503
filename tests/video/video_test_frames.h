// Test animations for the video writers: a drawn stand-in (anti-aliased disc, no LibTorch needed) and,
// where the svg and raster modules are built, a real clipart (twemoji fox, else the example dancer)
// rendered by our rasterizer, both moved per frame over transparency or a drifting gradient; and
// flat-colour frames with few colours (exact palettes).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"
#include "test_paths.h"

#if ANICLIPART_VIDEO_TEST_CLIPART
#include <ATen/ATen.h>

#include "aniclipart/raster/render.h"
#include "aniclipart/svg/read_svg.h"
#endif

namespace aniclipart::test {

/// Paints a drifting diagonal colour gradient (frame i of n) under a straight-RGBA frame and makes
/// it opaque: thousands of colours, the hard case for GIF palettes.
inline void put_over_gradient(imageio::ImageRgba8& f, int i, int n) {
  const int w = f.width, h = f.height;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = f.pixels.data() + (static_cast<size_t>(y) * w + x) * 4;
      const double u = static_cast<double>(x) / w, v = static_cast<double>(y) / h;
      const double bg[3] = {255 * (0.5 + 0.5 * std::sin(2 * M_PI * (u + 0.1 * i / n))), 255 * v,
                            255 * (0.5 + 0.5 * std::cos(2 * M_PI * (u * v + 0.2 * i / n)))};
      const double a = p[3] / 255.0;
      for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround(a * p[c] + (1 - a) * bg[c]));
      p[3] = 255;
    }
}

/// `n` frames w×h, straight RGBA, drawn without the rasterizer: an anti-aliased orange disc with a
/// blue stripe (4×4 supersampled coverage), moving on a small circle and rocking ±15°. With
/// `gradient`, over the drifting gradient (opaque); otherwise over transparency.
inline std::vector<imageio::ImageRgba8> synthetic_frames(int n, int w, int h, bool gradient) {
  std::vector<imageio::ImageRgba8> frames(n);
  for (int i = 0; i < n; ++i) {
    imageio::ImageRgba8& f = frames[i];
    f.width = w;
    f.height = h;
    f.pixels.assign(static_cast<size_t>(w) * h * 4, 0);
    const double t = 2 * M_PI * i / n;
    const double cx = w / 2.0 + 0.08 * w * std::cos(t), cy = h / 2.0 + 0.08 * h * std::sin(t);
    const double angle = 15 * M_PI / 180 * std::sin(t), radius = 0.3 * std::min(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double disc = 0, stripe = 0;
        for (int sy = 0; sy < 4; ++sy)
          for (int sx = 0; sx < 4; ++sx) {
            const double dx = x + (sx + 0.5) / 4 - cx, dy = y + (sy + 0.5) / 4 - cy;
            if (std::hypot(dx, dy) < radius) {
              disc += 1.0 / 16;
              if (std::fabs(dx * std::sin(angle) - dy * std::cos(angle)) < 0.2 * radius) stripe += 1.0 / 16;
            }
          }
        if (disc <= 0) continue;
        const double s = stripe / disc;  // share of the covered part that is stripe
        uint8_t* p = f.pixels.data() + (static_cast<size_t>(y) * w + x) * 4;
        p[0] = static_cast<uint8_t>(std::lround(240 * (1 - s) + 30 * s));
        p[1] = static_cast<uint8_t>(std::lround(140 * (1 - s) + 60 * s));
        p[2] = static_cast<uint8_t>(std::lround(40 * (1 - s) + 200 * s));
        p[3] = static_cast<uint8_t>(std::lround(255 * disc));
      }
    if (gradient) put_over_gradient(f, i, n);
  }
  return frames;
}

#if ANICLIPART_VIDEO_TEST_CLIPART
/// The clipart file used for test animations: twemoji 1f98a (fox), else the example dancer.
inline std::string video_clipart_path() {
  for (const std::string& p : {npm_clipart_path("@twemoji/svg/1f98a.svg"),
                               std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

/// Like synthetic_frames, with a real clipart rendered by our rasterizer at 60% of the frame.
inline std::vector<imageio::ImageRgba8> clipart_frames(int n, int w, int h, bool gradient) {
  std::vector<imageio::ImageRgba8> frames(n);
  const svg::Scene scene = svg::read_svg_file(video_clipart_path());
  for (int i = 0; i < n; ++i) {
    imageio::ImageRgba8& f = frames[i];
    f.width = w;
    f.height = h;
    const double t = 2 * M_PI * i / n;
    const double cx = w / 2.0 + 0.08 * w * std::cos(t), cy = h / 2.0 + 0.08 * h * std::sin(t);
    const double angle = 15 * M_PI / 180 * std::sin(t);
    const double s = 0.6 * std::min(w / scene.width, h / scene.height);
    raster::RenderOptions o;
    o.width = w;
    o.height = h;
    const double ca = std::cos(angle) * s, sa = std::sin(angle) * s;
    // scene centre → origin, scale and rotate, → (cx, cy)
    o.view = svg::Affine{ca, sa, -sa, ca, cx, cy} * svg::Affine::translate(-scene.width / 2, -scene.height / 2);
    const at::Tensor img = raster::to_straight_rgba8(raster::render_scene(scene, o)).contiguous();
    f.pixels.assign(img.data_ptr<uint8_t>(), img.data_ptr<uint8_t>() + static_cast<size_t>(w) * h * 4);
    if (gradient) put_over_gradient(f, i, n);
  }
  return frames;
}
#endif

/// `n` frames w×h of axis-aligned rectangles in 5 flat opaque colours (no anti-aliasing), moving.
inline std::vector<imageio::ImageRgba8> flat_frames(int n, int w, int h) {
  const uint8_t colors[5][3] = {{250, 250, 245}, {220, 40, 40}, {30, 90, 200}, {20, 20, 20}, {240, 200, 30}};
  std::vector<imageio::ImageRgba8> frames(n);
  for (int i = 0; i < n; ++i) {
    auto& f = frames[i];
    f.width = w, f.height = h;
    f.pixels.resize(static_cast<size_t>(w) * h * 4);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int k = 0;
        if (x >= 4 + 3 * i && x < 20 + 3 * i && y >= 5 && y < 25) k = 1;
        if (x >= 10 && x < 30 && y >= 2 * i && y < 12 + 2 * i) k = 2;
        if ((x + y + i) % 17 == 0) k = 3;
        if (x > w - 8 && y > h - 8) k = 4;
        uint8_t* p = f.pixels.data() + (static_cast<size_t>(y) * w + x) * 4;
        p[0] = colors[k][0], p[1] = colors[k][1], p[2] = colors[k][2], p[3] = 255;
      }
  }
  return frames;
}

/// A scratch directory unique to the running test (removed and re-created).
inline std::string video_scratch(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(temp_dir()) / ("aniclipart_video_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

/// Files in `dir` (names only), to check that failures leave nothing behind.
inline std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// Mean absolute difference of RGB (0–255) between two same-size RGBA images.
inline double mean_abs_rgb(const imageio::ImageRgba8& a, const imageio::ImageRgba8& b) {
  double s = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4)
    for (int c = 0; c < 3; ++c) s += std::abs(a.pixels[i + c] - b.pixels[i + c]), ++n;
  return n ? s / n : 0;
}

/// Mean absolute difference of RGB between the k×k block means of two same-size RGBA images: how
/// far apart they look from a little distance (dithering trades per-pixel error for this).
inline double block_mean_abs_rgb(const imageio::ImageRgba8& a, const imageio::ImageRgba8& b, int k) {
  double s = 0;
  size_t n = 0;
  for (int by = 0; by + k <= a.height; by += k)
    for (int bx = 0; bx + k <= a.width; bx += k)
      for (int c = 0; c < 3; ++c) {
        double d = 0;
        for (int y = by; y < by + k; ++y)
          for (int x = bx; x < bx + k; ++x) {
            const size_t i = (static_cast<size_t>(y) * a.width + x) * 4 + c;
            d += a.pixels[i] - b.pixels[i];
          }
        s += std::abs(d) / (k * k), ++n;
      }
  return n ? s / n : 0;
}

/// PSNR in dB of RGB between two same-size RGBA images (peak 255).
inline double psnr_rgb(const imageio::ImageRgba8& a, const imageio::ImageRgba8& b) {
  double se = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4)
    for (int c = 0; c < 3; ++c) {
      const double d = a.pixels[i + c] - b.pixels[i + c];
      se += d * d, ++n;
    }
  if (se == 0) return 99;
  return 10 * std::log10(255.0 * 255.0 / (se / n));
}

/// `frame` composited over an opaque colour (what GIF/MP4 show), as straight RGBA with alpha 255.
inline imageio::ImageRgba8 over_color(const imageio::ImageRgba8& frame, uint8_t r, uint8_t g, uint8_t b) {
  imageio::ImageRgba8 out = frame;
  const int bg[3] = {r, g, b};
  for (size_t i = 0; i < out.pixels.size(); i += 4) {
    const int a = frame.pixels[i + 3];
    for (int c = 0; c < 3; ++c) out.pixels[i + c] = static_cast<uint8_t>((a * frame.pixels[i + c] + (255 - a) * bg[c] + 127) / 255);
    out.pixels[i + 3] = 255;
  }
  return out;
}

}  // namespace aniclipart::test
