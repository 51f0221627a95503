// Shared helpers for the vector_anim tests: real clipart scaled to a small canvas, animated by a
// smooth non-rigid warp (a sine bend) with per-path fitted affines for the gradients; renders of
// our frames, of rlottie and of headless Chromium, and image differences.
#pragma once

#include <gtest/gtest.h>

#include <ATen/ATen.h>
#include <rlottie_capi.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/vector_anim/vector_animation.h"
#include "test_paths.h"

namespace aniclipart::vector_anim::test {

/// The test clipart: human-like (our dancer: linear + radial gradients, round-capped strokes),
/// an openclipart drawing with gradients and strokes, a layered twemoji (42 paths).
inline std::vector<std::string> clipart_files() {
  return {std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg",
          aniclipart::test::openclipart_path("food/fruit/lemon.svg"),
          aniclipart::test::npm_clipart_path("@twemoji/svg/1fab4.svg")};
}

/// `p` mapped by `m`, with everything that scales with the canvas (stroke widths, dashes).
inline svg::Scene transformed(const svg::Scene& s, double scale) {
  svg::Scene o = s;
  const svg::Affine m = svg::Affine::scale(scale, scale);
  o.width = std::round(s.width * scale);
  o.height = std::round(s.height * scale);
  for (svg::Path& p : o.paths) {
    for (svg::Contour& c : p.contours)
      for (svg::Vec2& v : c.points) v = m.apply(v);
    for (svg::Paint* paint : {&p.fill, &p.stroke})
      if (paint->kind == svg::Paint::Kind::Gradient) paint->gradient.to_canvas = m * paint->gradient.to_canvas;
    p.stroke_style.width *= scale;
    for (double& d : p.stroke_style.dashes) d *= scale;
    p.stroke_style.dash_offset *= scale;
  }
  return o;
}

/// The clipart at `file`, scaled so that its longer side is `size` pixels (canvas rounded).
inline svg::Scene load_fitted(const std::string& file, double size) {
  const svg::Scene s = svg::read_svg_file(file);
  return transformed(s, size / std::max(s.width, s.height));
}

/// The sine bend of frame f of F: x sways with height, y bobs with x; amplitude ~8% of the canvas.
inline svg::Vec2 bend(svg::Vec2 p, const svg::Scene& s, int f, int frames) {
  const double phase = std::sin(2 * M_PI * f / frames);
  return {p.x + 0.08 * s.width * phase * std::sin(M_PI * p.y / s.height),
          p.y + 0.04 * s.height * phase * std::cos(M_PI * p.x / s.width)};
}

/// Least-squares affine taking `from` to `to` (translation only when the points are degenerate).
inline svg::Affine fit_affine(const std::vector<svg::Vec2>& from, const std::vector<svg::Vec2>& to) {
  double n[3][3] = {}, bx[3] = {}, by[3] = {};
  svg::Vec2 mean_shift{0, 0};
  for (size_t i = 0; i < from.size(); ++i) {
    const double r[3] = {from[i].x, from[i].y, 1};
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) n[a][b] += r[a] * r[b];
      bx[a] += r[a] * to[i].x;
      by[a] += r[a] * to[i].y;
    }
    mean_shift = mean_shift + (1.0 / from.size()) * (to[i] - from[i]);
  }
  const auto det3 = [](double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det3(n);
  if (from.size() < 3 || std::abs(d) < 1e-9 * std::pow(n[2][2] + 1, 3))
    return svg::Affine::translate(mean_shift.x, mean_shift.y);
  const auto solve = [&](const double rhs[3], int col) {
    double m[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[a][b] = b == col ? rhs[a] : n[a][b];
    return det3(m) / d;
  };
  return {solve(bx, 0), solve(by, 0), solve(bx, 1), solve(by, 1), solve(bx, 2), solve(by, 2)};
}

/// F frames of `s` bent by `bend`; each gradient gets the affine fitted to its path's motion.
inline VectorAnimation sine_bend_animation(const svg::Scene& s, int frames, double fps) {
  VectorAnimation a;
  a.fps = fps;
  for (int f = 0; f < frames; ++f) {
    svg::Scene o = s;
    for (svg::Path& p : o.paths) {
      std::vector<svg::Vec2> from, to;
      for (svg::Contour& c : p.contours)
        for (svg::Vec2& v : c.points) {
          from.push_back(v);
          v = bend(v, s, f, frames);
          to.push_back(v);
        }
      const svg::Affine fit = fit_affine(from, to);
      for (svg::Paint* paint : {&p.fill, &p.stroke})
        if (paint->kind == svg::Paint::Kind::Gradient) paint->gradient.to_canvas = fit * paint->gradient.to_canvas;
    }
    a.frames.push_back(std::move(o));
  }
  return a;
}

/// Puts the first half of the paths that have no opacity group into a new one (`opacity`).
inline void add_opacity_group(VectorAnimation& a, float opacity) {
  for (svg::Scene& s : a.frames) {
    s.opacity_groups.push_back({"test-group", opacity, -1});
    for (size_t i = 0; i < s.paths.size() / 2; ++i)
      if (s.paths[i].opacity_group < 0) s.paths[i].opacity_group = static_cast<int>(s.opacity_groups.size()) - 1;
  }
}

/// An image as straight RGB in [0, 1] composited over white, row-major, 3 floats per pixel.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<float> rgb;
};

/// Our own render of `scene` (raster::render_scene at its canvas size) over white.
inline RgbImage render_ours(const svg::Scene& scene) {
  const raster::RenderOptions o = raster::fit_options(scene, static_cast<int>(scene.width), static_cast<int>(scene.height));
  const at::Tensor t = raster::render_scene(scene, o).contiguous();
  RgbImage im{o.width, o.height, std::vector<float>(static_cast<size_t>(o.width) * o.height * 3)};
  const float* p = t.data_ptr<float>();
  for (size_t i = 0; i < static_cast<size_t>(o.width) * o.height; ++i)
    for (int c = 0; c < 3; ++c) im.rgb[3 * i + c] = p[4 * i + c] + (1 - p[4 * i + 3]);
  return im;
}

/// Frame `frame` of a Lottie JSON rendered by rlottie at width × height, over white.
inline RgbImage render_rlottie(const std::string& json, int frame, int width, int height) {
  Lottie_Animation* anim = lottie_animation_from_data(json.c_str(), "aniclipart-test", "");
  EXPECT_NE(anim, nullptr) << "rlottie could not load the JSON";
  RgbImage im{width, height, std::vector<float>(static_cast<size_t>(width) * height * 3, 1.f)};
  if (!anim) return im;
  std::vector<uint32_t> buf(static_cast<size_t>(width) * height, 0);
  lottie_animation_render(anim, static_cast<size_t>(frame), buf.data(), static_cast<size_t>(width),
                          static_cast<size_t>(height), static_cast<size_t>(width) * 4);
  lottie_animation_destroy(anim);
  for (size_t i = 0; i < buf.size(); ++i) {
    // ARGB32, premultiplied.
    const uint32_t v = buf[i];
    const float a = static_cast<float>(v >> 24) / 255.f;
    const float ch[3] = {static_cast<float>((v >> 16) & 255) / 255.f, static_cast<float>((v >> 8) & 255) / 255.f,
                         static_cast<float>(v & 255) / 255.f};
    for (int c = 0; c < 3; ++c) im.rgb[3 * i + c] = ch[c] + (1 - a);
  }
  return im;
}

/// The `w` × `h` cell at (x0, y0) of a screenshot, RGB over white (screenshots are opaque).
inline RgbImage crop(const imageio::ImageRgba8& shot, int x0, int y0, int w, int h) {
  RgbImage im{w, h, std::vector<float>(static_cast<size_t>(w) * h * 3, 1.f)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x0 + x >= shot.width || y0 + y >= shot.height) continue;
      const size_t s = 4 * (static_cast<size_t>(y0 + y) * shot.width + x0 + x);
      const float a = shot.pixels[s + 3] / 255.f;
      for (int c = 0; c < 3; ++c)
        im.rgb[3 * (static_cast<size_t>(y) * w + x) + c] = shot.pixels[s + c] / 255.f * a + (1 - a);
    }
  return im;
}

/// Mean absolute difference over all pixels and channels, in [0, 1].
inline double mean_abs_diff(const RgbImage& a, const RgbImage& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return 1;
  double s = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) s += std::abs(a.rgb[i] - b.rgb[i]);
  return s / a.rgb.size();
}

/// Headless Chromium's executable, or "" when it is not installed.
inline std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

/// Runs a shell command, returns its exit status.
inline int run(const std::string& cmd) { return std::system(cmd.c_str()); }

/// A fresh scratch folder for one test.
inline std::string scratch(const std::string& name) {
  const std::string d = aniclipart::test::temp_dir() + "/aniclipart_vector_anim_" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// Screenshot of `html` (a file) in headless Chromium with a width × height viewport.
inline imageio::ImageRgba8 chromium_screenshot(const std::string& html, int width, int height, const std::string& png) {
  const std::string cmd = chromium() +
                          " --headless --no-sandbox --disable-gpu --hide-scrollbars --force-device-scale-factor=1"
                          " --user-data-dir=" + std::filesystem::path(png).parent_path().string() + "/profile" +
                          " --window-size=" + std::to_string(width) + "," + std::to_string(height) +
                          " --screenshot=" + png + " file://" + html + " >" + png + ".log 2>&1";
  const int rc = run(cmd);
  EXPECT_EQ(rc, 0) << cmd;
  return imageio::read_png(png);
}

/// The message of the exception that `f` throws, or "" when it throws nothing.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace aniclipart::vector_anim::test
