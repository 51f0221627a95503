#include "aniclipart/video/webp.h"

#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/video/probe.h"
#include "video_test_frames.h"

using namespace aniclipart;
using test::synthetic_frames;
using test::files_in;
using test::video_scratch;

namespace {
// Pixels that differ, ignoring the colour under fully transparent pixels (WebP does not keep it).
size_t visible_differences(const imageio::ImageRgba8& a, const imageio::ImageRgba8& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) {
    if (a.pixels[i + 3] != b.pixels[i + 3]) {
      ++n;
      continue;
    }
    if (a.pixels[i + 3] == 0) continue;
    if (a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] || a.pixels[i + 2] != b.pixels[i + 2]) ++n;
  }
  return n;
}
}  // namespace

TEST(write_webp, lossless_animation_with_alpha_decodes_exactly_with_timing_and_loop) {
  const std::string dir = video_scratch("webp_lossless");
  const auto frames = synthetic_frames(12, 128, 96, false);
  video::WebpOptions o;  // 8 fps, lossless
  o.loop = 0;
  video::write_webp(dir + "/a.webp", frames, o);
  const video::DecodedVideo d = video::decode_video(dir + "/a.webp");
  EXPECT_EQ(d.info.codec, "webp");
  EXPECT_EQ(d.info.width, 128);
  EXPECT_EQ(d.info.height, 96);
  EXPECT_TRUE(d.info.has_alpha);
  EXPECT_EQ(d.info.loop, 0);
  ASSERT_EQ(d.info.frame_count, 12);
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(d.info.timestamps[i], i * 0.125, 1e-9);
    EXPECT_NEAR(d.info.durations[i], 0.125, 1e-9);
    EXPECT_EQ(visible_differences(frames[i], d.frames[i]), 0u) << "frame " << i;
  }
}

TEST(write_webp, twenty_four_fps_uses_millisecond_timestamps_without_drift) {
  const std::string dir = video_scratch("webp_24");
  const auto frames = test::flat_frames(24, 40, 30);
  video::WebpOptions o;
  o.fps = 24;
  o.loop = 2;
  video::write_webp(dir + "/a.webp", frames, o);
  const auto info = video::probe_video(dir + "/a.webp");
  ASSERT_EQ(info.frame_count, 24);
  EXPECT_EQ(info.loop, 2);
  EXPECT_NEAR(info.duration(), 1.0, 1e-9);
  for (int i = 0; i < 24; ++i) EXPECT_NEAR(info.timestamps[i], i / 24.0, 0.0005 + 1e-9) << i;
}

// Lossy threshold: PSNR ≥ 30 dB on RGB composited over white (quality 80; measured 35.5 dB, twemoji 36.4), and
// alpha within 2/255 on average (alpha_quality 100 is lossless alpha, blending may round).
TEST(write_webp, lossy_keeps_alpha_and_is_close) {
  const std::string dir = video_scratch("webp_lossy");
  const auto frames = synthetic_frames(8, 128, 128, false);
  video::WebpOptions o;
  o.lossless = false;
  o.quality = 80;
  video::write_webp(dir + "/a.webp", frames, o);
  const auto d = video::decode_video(dir + "/a.webp");
  ASSERT_EQ(d.frames.size(), frames.size());
  EXPECT_TRUE(d.info.has_alpha);
  for (size_t i = 0; i < frames.size(); ++i) {
    const double psnr = test::psnr_rgb(test::over_color(frames[i], 255, 255, 255), test::over_color(d.frames[i], 255, 255, 255));
    double alpha_err = 0;
    for (size_t k = 3; k < frames[i].pixels.size(); k += 4) alpha_err += std::abs(frames[i].pixels[k] - d.frames[i].pixels[k]);
    alpha_err /= frames[i].pixels.size() / 4;
    if (i == 0) std::cout << "webp lossy psnr " << psnr << " dB, alpha mean abs " << alpha_err << "\n";
    EXPECT_GE(psnr, 30) << "frame " << i;
    EXPECT_LE(alpha_err, 2) << "frame " << i;
  }
}

TEST(write_webp, identical_consecutive_frames_merge_into_one_longer_frame) {
  // libwebp's behaviour, documented in docs/export.md: the total duration is kept.
  const std::string dir = video_scratch("webp_hold");
  const auto a = test::flat_frames(2, 16, 16);
  video::write_webp(dir + "/h.webp", {a[0], a[0], a[0], a[1]}, {});
  const auto info = video::probe_video(dir + "/h.webp");
  ASSERT_EQ(info.frame_count, 2);
  EXPECT_NEAR(info.durations[0], 0.375, 1e-9);
  EXPECT_NEAR(info.duration(), 0.5, 1e-9);
}

TEST(write_webp, bad_requests_and_unwritable_paths_are_errors_that_leave_no_file) {
  const std::string dir = video_scratch("webp_errors");
  const auto frames = test::flat_frames(2, 8, 8);
  video::WebpOptions o;
  EXPECT_THROW(video::write_webp(dir + "/x.webp", {}, o), Error);
  auto mixed = frames;
  mixed[0] = test::flat_frames(1, 8, 9)[0];
  EXPECT_THROW(video::write_webp(dir + "/x.webp", mixed, o), Error);
  o.fps = -2;
  EXPECT_THROW(video::write_webp(dir + "/x.webp", frames, o), Error);
  o.fps = 8;
  o.quality = 101;
  EXPECT_THROW(video::write_webp(dir + "/x.webp", frames, o), Error);
  EXPECT_TRUE(files_in(dir).empty());
  try {
    video::write_webp(dir + "/missing/x.webp", frames, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find(dir + "/missing/x.webp"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(files_in(dir).empty());
}
