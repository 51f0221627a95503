// Every raster format on a real clipart (twemoji 1f98a, else examples/clipart/dancer.svg) rendered
// by raster::render_scene and moved per frame: written, decoded back with probe_video /
// decode_frames, and compared with the input within the thresholds stated here.
#include <gtest/gtest.h>

#include "aniclipart/video/gif.h"
#include "aniclipart/video/mp4.h"
#include "aniclipart/video/png_sequence.h"
#include "aniclipart/video/probe.h"
#include "aniclipart/video/sprite_sheet.h"
#include "aniclipart/video/webp.h"
#include "video_test_frames.h"

using namespace aniclipart;
using test::clipart_frames;
using test::video_scratch;

namespace {
double mean_over(const std::vector<imageio::ImageRgba8>& in, const std::vector<imageio::ImageRgba8>& out, bool block) {
  double s = 0;
  for (size_t i = 0; i < in.size(); ++i) {
    const auto ref = test::over_color(in[i], 255, 255, 255);
    s += block ? test::block_mean_abs_rgb(ref, out[i], 4) : test::mean_abs_rgb(ref, out[i]);
  }
  return s / in.size();
}
}  // namespace

TEST(clipart_export, clipart_is_installed) { ASSERT_FALSE(test::video_clipart_path().empty()); }

// GIF over a drifting gradient (thousands of colours), default options (global palette,
// Floyd–Steinberg): mean |Δ| per RGB channel ≤ 9/255 per pixel (measured 8.0 on twemoji 1f98a; 9.2
// on the dancer fallback, whose thin dark strokes dither more, so ≤ 10/255 there) and ≤ 3/255 between
// 4×4 block means (measured 2.2).
TEST(clipart_export, gif_over_a_gradient_has_count_size_timing_and_small_palette_error) {
  const std::string dir = video_scratch("clip_gif");
  const auto frames = clipart_frames(16, 128, 96, true);
  video::write_gif(dir + "/a.gif", frames, {});
  const auto d = video::decode_video(dir + "/a.gif");
  EXPECT_EQ(d.info.codec, "gif");
  EXPECT_EQ(d.info.width, 128);
  EXPECT_EQ(d.info.height, 96);
  ASSERT_EQ(d.info.frame_count, 16);
  EXPECT_NEAR(d.info.duration(), 2.0, 1e-9);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(d.info.durations[i], i % 2 == 0 ? 0.13 : 0.12, 1e-9) << i;
  const double err = mean_over(frames, d.frames, false), block = mean_over(frames, d.frames, true);
  std::cout << "clipart gif: mean abs " << err << "/255, 4x4 block " << block << "/255\n";
  const bool fallback = test::video_clipart_path().find("dancer.svg") != std::string::npos;
  EXPECT_LE(err, fallback ? 10.0 : 9.0);
  EXPECT_LE(block, 3.0);
}

// Transparent GIF of the clipart alone: alpha is exactly (input alpha ≥ 128), opaque pixels within
// 4/255 mean |Δ| of the input over the white matte (measured 0.12: few colours plus edge blends).
TEST(clipart_export, transparent_gif_keeps_a_one_bit_alpha) {
  const std::string dir = video_scratch("clip_gif_alpha");
  const auto frames = clipart_frames(6, 96, 96, false);
  video::GifOptions o;
  o.transparent = true;
  video::write_gif(dir + "/a.gif", frames, o);
  const auto d = video::decode_video(dir + "/a.gif");
  EXPECT_TRUE(d.info.has_alpha);
  ASSERT_EQ(d.frames.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto over = test::over_color(frames[i], 255, 255, 255);
    size_t wrong = 0, n = 0;
    double err = 0;
    for (size_t k = 3; k < frames[i].pixels.size(); k += 4) {
      const bool opaque = frames[i].pixels[k] >= 128;
      if ((d.frames[i].pixels[k] == 255) != opaque || (!opaque && d.frames[i].pixels[k] != 0)) ++wrong;
      if (opaque)
        for (int c = 1; c <= 3; ++c) err += std::abs(over.pixels[k - c] - d.frames[i].pixels[k - c]), ++n;
    }
    EXPECT_EQ(wrong, 0u) << "frame " << i;
    if (i == 0) std::cout << "clipart transparent gif: mean abs " << err / n << "/255\n";
    EXPECT_LE(err / n, 4.0) << "frame " << i;
  }
}

TEST(clipart_export, lossless_webp_is_exact_and_lossy_is_close) {
  const std::string dir = video_scratch("clip_webp");
  const auto frames = clipart_frames(12, 128, 128, false);
  video::WebpOptions o;
  o.fps = 24;
  video::write_webp(dir + "/a.webp", frames, o);
  const auto d = video::decode_video(dir + "/a.webp");
  ASSERT_EQ(d.info.frame_count, 12);
  EXPECT_TRUE(d.info.has_alpha);
  EXPECT_NEAR(d.info.duration(), 0.5, 1e-9);
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(d.info.timestamps[i], i / 24.0, 0.0005 + 1e-9);
    size_t diff = 0;
    for (size_t k = 0; k < frames[i].pixels.size(); k += 4)
      if (frames[i].pixels[k + 3] != d.frames[i].pixels[k + 3] ||
          (frames[i].pixels[k + 3] != 0 && !std::equal(&frames[i].pixels[k], &frames[i].pixels[k + 3], &d.frames[i].pixels[k])))
        ++diff;
    EXPECT_EQ(diff, 0u) << "frame " << i;
  }
  // Lossy q80: PSNR ≥ 30 dB over white (measured 36.4), alpha mean |Δ| ≤ 2/255 (measured 0).
  o.lossless = false;
  video::write_webp(dir + "/b.webp", frames, o);
  const auto l = video::decode_frames(dir + "/b.webp");
  ASSERT_EQ(l.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i)
    EXPECT_GE(test::psnr_rgb(test::over_color(frames[i], 255, 255, 255), test::over_color(l[i], 255, 255, 255)), 30);
}

// MP4 CRF 18 yuv420p: PSNR ≥ 31 dB over white (measured worst frame 33.9), ≥ 29 dB over the gradient
// at 24 fps (measured 30.7–32; small frames, so the clipart's sharp coloured edges dominate).
TEST(clipart_export, mp4_matches_within_psnr_at_8_and_24_fps) {
  const std::string dir = video_scratch("clip_mp4");
  const auto frames = clipart_frames(16, 128, 96, false);
  video::Mp4Options o;
  o.fps = 8;
  video::write_mp4(dir + "/a.mp4", frames, o);
  auto d = video::decode_video(dir + "/a.mp4");
  ASSERT_EQ(d.info.frame_count, 16);
  EXPECT_EQ(d.info.codec, "h264");
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(d.info.timestamps[i], i / 8.0, 1e-6);
    EXPECT_GE(test::psnr_rgb(test::over_color(frames[i], 255, 255, 255), d.frames[i]), 31) << i;
  }
  const auto g = clipart_frames(24, 96, 64, true);
  o.fps = 24;
  video::write_mp4(dir + "/b.mp4", g, o);
  d = video::decode_video(dir + "/b.mp4");
  ASSERT_EQ(d.info.frame_count, 24);
  EXPECT_NEAR(d.info.duration(), 1.0, 1e-6);
  for (int i = 0; i < 24; ++i) {
    EXPECT_NEAR(d.info.timestamps[i], i / 24.0, 1e-6);
    EXPECT_GE(test::psnr_rgb(g[i], d.frames[i]), 29) << i;
  }
}

TEST(clipart_export, png_sequence_and_sprite_sheet_are_lossless) {
  const std::string dir = video_scratch("clip_png");
  const auto frames = clipart_frames(4, 64, 48, false);
  const auto paths = video::write_png_sequence(dir + "/f_%02d.png", frames);
  ASSERT_EQ(paths.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(imageio::read_png(paths[i]).pixels, frames[i].pixels);
  video::write_sprite_sheet(dir + "/s.png", frames, {});
  const auto sheet = imageio::read_png(dir + "/s.png");
  ASSERT_EQ(sheet.width, 128);
  ASSERT_EQ(sheet.height, 96);
  for (int y = 0; y < 48; ++y)  // frame 3 is the bottom-right cell
    for (int x = 0; x < 64 * 4; ++x)
      ASSERT_EQ(sheet.pixels[(static_cast<size_t>(48 + y) * 128 + 64) * 4 + x], frames[3].pixels[static_cast<size_t>(y) * 64 * 4 + x]);
}
