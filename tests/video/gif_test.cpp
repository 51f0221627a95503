#include "aniclipart/video/gif.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/video/probe.h"
#include "video_test_frames.h"

using namespace aniclipart;
using test::synthetic_frames;
using test::files_in;
using test::video_scratch;

namespace {
double mean_abs_over_frames(const std::vector<imageio::ImageRgba8>& in, const std::vector<imageio::ImageRgba8>& out) {
  double s = 0;
  for (size_t i = 0; i < in.size(); ++i) s += test::mean_abs_rgb(test::over_color(in[i], 255, 255, 255), out[i]);
  return s / in.size();
}
double block_error_over_frames(const std::vector<imageio::ImageRgba8>& in, const std::vector<imageio::ImageRgba8>& out) {
  double s = 0;
  for (size_t i = 0; i < in.size(); ++i) s += test::block_mean_abs_rgb(test::over_color(in[i], 255, 255, 255), out[i], 4);
  return s / in.size();
}
size_t count_of(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}
}  // namespace

// Palette error thresholds on the gradient-rich animation (an anti-aliased figure over a drifting
// 3-channel gradient that covers much of the RGB cube: far more than 256 colours). Per pixel, mean
// |Δ| per RGB channel ≤ 9/255 in every mode (measured 3.5–7.1; dithering raises it on purpose);
// between 4×4 block means (what the eye sees), ≤ 3/255 with the default Floyd–Steinberg (measured
// 1.1–2.0) and ≤ 5/255 in any mode (None: 1.4–2.9, Ordered 1.9–3.4). The real-clipart version is
// in clipart_export_test.cpp.
constexpr double kGifMeanAbsGradient = 9.0;
constexpr double kGifBlockErrorDefault = 3.0;
constexpr double kGifBlockErrorAny = 5.0;

TEST(write_gif, gradient_animation_decodes_with_frame_count_size_timing_and_small_palette_error) {
  const std::string dir = video_scratch("gif_gradient");
  const auto frames = synthetic_frames(16, 128, 96, true);
  video::GifOptions o;  // 8 fps, Floyd–Steinberg, global palette
  video::write_gif(dir + "/a.gif", frames, o);
  const video::DecodedVideo d = video::decode_video(dir + "/a.gif");
  EXPECT_EQ(d.info.codec, "gif");
  EXPECT_EQ(d.info.width, 128);
  EXPECT_EQ(d.info.height, 96);
  ASSERT_EQ(d.info.frame_count, 16);
  ASSERT_EQ(d.frames.size(), 16u);
  EXPECT_NEAR(d.info.duration(), 2.0, 1e-9);  // exact: 16 frames at 8 fps
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(d.info.durations[i], i % 2 == 0 ? 0.13 : 0.12, 1e-9) << i;
    EXPECT_NEAR(d.info.timestamps[i], i / 8.0, 0.005 + 1e-9) << i;
  }
  const double err = mean_abs_over_frames(frames, d.frames), block = block_error_over_frames(frames, d.frames);
  std::cout << "gif gradient mean abs error " << err << "/255, 4x4 block means " << block << "/255\n";
  EXPECT_LE(err, kGifMeanAbsGradient);
  EXPECT_LE(block, kGifBlockErrorDefault);
  EXPECT_FALSE(d.info.has_alpha);
}

TEST(write_gif, every_dither_and_palette_mode_stays_within_the_palette_error) {
  const std::string dir = video_scratch("gif_modes");
  const auto frames = synthetic_frames(6, 96, 96, true);
  double block_none = 0, block_fs = 0;
  for (auto dither : {video::Dither::None, video::Dither::Ordered, video::Dither::FloydSteinberg})
    for (auto pal : {video::GifPalette::Global, video::GifPalette::PerFrame}) {
      video::GifOptions o;
      o.dither = dither;
      o.palette = pal;
      video::write_gif(dir + "/m.gif", frames, o);
      const auto out = video::decode_frames(dir + "/m.gif");
      ASSERT_EQ(out.size(), frames.size());
      const double err = mean_abs_over_frames(frames, out), block = block_error_over_frames(frames, out);
      std::cout << "gif dither " << int(dither) << " palette " << int(pal) << ": " << err << "/255, 4x4 " << block << "\n";
      EXPECT_LE(err, kGifMeanAbsGradient) << int(dither) << " " << int(pal);
      EXPECT_LE(block, kGifBlockErrorAny) << int(dither) << " " << int(pal);
      if (pal == video::GifPalette::Global && dither == video::Dither::None) block_none = block;
      if (pal == video::GifPalette::Global && dither == video::Dither::FloydSteinberg) block_fs = block;
    }
  EXPECT_LT(block_fs, block_none);  // error diffusion keeps local colour better than nearest
}

TEST(write_gif, twenty_four_fps_spreads_the_rounding_so_the_total_is_exact) {
  const std::string dir = video_scratch("gif_24");
  const auto frames = test::flat_frames(24, 40, 30);
  video::GifOptions o;
  o.fps = 24;
  video::write_gif(dir + "/a.gif", frames, o);
  const auto info = video::probe_video(dir + "/a.gif");
  ASSERT_EQ(info.frame_count, 24);
  EXPECT_NEAR(info.duration(), 1.0, 1e-9);
  for (int i = 0; i < 24; ++i) {
    EXPECT_TRUE(std::abs(info.durations[i] - 0.04) < 1e-9 || std::abs(info.durations[i] - 0.05) < 1e-9) << i;
    EXPECT_NEAR(info.timestamps[i], i / 24.0, 0.005 + 1e-9) << i;
  }
}

TEST(write_gif, few_colours_give_an_exact_palette_and_lossless_frames) {
  const std::string dir = video_scratch("gif_exact");
  const auto frames = test::flat_frames(8, 48, 40);
  video::write_gif(dir + "/a.gif", frames, {});
  const auto out = video::decode_frames(dir + "/a.gif");
  ASSERT_EQ(out.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(out[i].pixels, frames[i].pixels) << "frame " << i;
}

TEST(write_gif, transparency_keeps_a_one_bit_alpha_and_mattes_edges_over_the_background) {
  const std::string dir = video_scratch("gif_alpha");
  const auto frames = synthetic_frames(6, 96, 96, false);
  for (auto pal : {video::GifPalette::Global, video::GifPalette::PerFrame}) {
    video::GifOptions o;
    o.transparent = true;
    o.background = {255, 255, 255};
    o.palette = pal;
    video::write_gif(dir + "/a.gif", frames, o);
    const auto d = video::decode_video(dir + "/a.gif");
    EXPECT_TRUE(d.info.has_alpha);
    ASSERT_EQ(d.frames.size(), frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
      size_t alpha_wrong = 0;
      double err = 0;
      size_t opaque = 0;
      const auto over = test::over_color(frames[i], 255, 255, 255);
      for (size_t k = 3; k < frames[i].pixels.size(); k += 4) {
        const bool in_opaque = frames[i].pixels[k] >= 128;
        if ((d.frames[i].pixels[k] == 255) != in_opaque) ++alpha_wrong;
        if (in_opaque)
          for (int c = 1; c <= 3; ++c) err += std::abs(over.pixels[k - c] - d.frames[i].pixels[k - c]), ++opaque;
      }
      EXPECT_EQ(alpha_wrong, 0u) << "frame " << i << " palette " << int(pal);  // no trails of earlier frames
      EXPECT_LE(err / opaque, kGifMeanAbsGradient) << "frame " << i;
    }
  }
}

TEST(write_gif, loop_extension_is_written_for_forever_and_repeats_but_not_for_one_play) {
  const std::string dir = video_scratch("gif_loop");
  const auto frames = test::flat_frames(2, 8, 8);
  video::GifOptions o;
  video::write_gif(dir + "/forever.gif", frames, o);
  std::string bytes = core::read_file(dir + "/forever.gif");
  size_t at = bytes.find("NETSCAPE2.0");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(bytes.substr(at + 11, 5), std::string("\x03\x01\x00\x00\x00", 5));
  o.loop = 3;  // three plays = two repeats
  video::write_gif(dir + "/three.gif", frames, o);
  bytes = core::read_file(dir + "/three.gif");
  at = bytes.find("NETSCAPE2.0");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(bytes.substr(at + 11, 5), std::string("\x03\x01\x02\x00\x00", 5));
  o.loop = 1;
  video::write_gif(dir + "/once.gif", frames, o);
  EXPECT_EQ(count_of(core::read_file(dir + "/once.gif"), "NETSCAPE2.0"), 0u);
}

TEST(write_gif, bad_requests_are_usage_errors_and_leave_no_file) {
  const std::string dir = video_scratch("gif_errors");
  const auto frames = test::flat_frames(2, 8, 8);
  auto expect_usage = [&](const std::vector<imageio::ImageRgba8>& f, const video::GifOptions& o, const char* what) {
    try {
      video::write_gif(dir + "/x.gif", f, o);
      FAIL() << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage) << what;
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  video::GifOptions o;
  expect_usage({}, o, "no frames");
  auto mixed = frames;
  mixed[1] = test::flat_frames(1, 9, 8)[0];
  expect_usage(mixed, o, "same size");
  o.fps = 0;
  expect_usage(frames, o, "fps must be > 0");
  o.fps = 60;
  expect_usage(frames, o, "above 50");
  o.fps = 8;
  o.loop = -1;
  expect_usage(frames, o, "loop");
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(write_gif, unwritable_path_is_bad_input_naming_it_and_an_existing_file_survives) {
  const std::string dir = video_scratch("gif_unwritable");
  const auto frames = test::flat_frames(2, 8, 8);
  const std::string path = dir + "/no_such_dir/x.gif";
  try {
    video::write_gif(path, frames, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  // A failed write (here: bad options) keeps the previous output intact.
  video::write_gif(dir + "/keep.gif", frames, {});
  const std::string before = core::read_file(dir + "/keep.gif");
  video::GifOptions bad;
  bad.fps = -1;
  EXPECT_THROW(video::write_gif(dir + "/keep.gif", frames, bad), Error);
  EXPECT_EQ(core::read_file(dir + "/keep.gif"), before);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"keep.gif"}));
}
