#include "aniclipart/video/mp4.h"

#include <gtest/gtest.h>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/video/probe.h"
#include "video_test_frames.h"

using namespace aniclipart;
using test::synthetic_frames;
using test::files_in;
using test::video_scratch;

// Frame-match thresholds, PSNR on RGB against the input composited over the background (CRF 18,
// yuv420p: chroma is halved, so sharp coloured edges cost most, and these frames are small, so
// edges are a large share of the pixels): the figure over white ≥ 31 dB (measured worst frame 32.3;
// twemoji 33.9), over a gradient at 96×64 ≥ 29 dB (twemoji: 30.7–32). A smooth gradient alone comes
// back at 52 dB even at CRF 0, so the colour conversion itself is not the limit.
constexpr double kMp4MinPsnr = 31;
constexpr double kMp4MinPsnrGradient = 29;

TEST(write_mp4, h264_yuv420p_decodes_with_frame_count_size_timing_and_psnr) {
  const std::string dir = video_scratch("mp4_basic");
  const auto frames = synthetic_frames(16, 128, 96, false);
  video::Mp4Options o;
  o.fps = 8;
  video::write_mp4(dir + "/a.mp4", frames, o);
  const video::DecodedVideo d = video::decode_video(dir + "/a.mp4");
  EXPECT_EQ(d.info.codec, "h264");
  EXPECT_EQ(d.info.pixel_format, "yuv420p");
  EXPECT_EQ(d.info.width, 128);
  EXPECT_EQ(d.info.height, 96);
  EXPECT_FALSE(d.info.has_alpha);
  ASSERT_EQ(d.info.frame_count, 16);
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(d.info.timestamps[i], i / 8.0, 1e-6) << i;
    EXPECT_NEAR(d.info.durations[i], 1 / 8.0, 1e-6) << i;
  }
  double worst = 1e9;
  for (int i = 0; i < 16; ++i) worst = std::min(worst, test::psnr_rgb(test::over_color(frames[i], 255, 255, 255), d.frames[i]));
  std::cout << "mp4 worst-frame psnr " << worst << " dB\n";
  EXPECT_GE(worst, kMp4MinPsnr);
}

TEST(write_mp4, twenty_four_fps_has_exact_timestamps_and_gradients_match) {
  const std::string dir = video_scratch("mp4_24");
  const auto frames = synthetic_frames(24, 96, 64, true);
  video::Mp4Options o;
  o.fps = 24;
  video::write_mp4(dir + "/a.mp4", frames, o);
  const auto d = video::decode_video(dir + "/a.mp4");
  ASSERT_EQ(d.info.frame_count, 24);
  EXPECT_NEAR(d.info.duration(), 1.0, 1e-6);
  for (int i = 0; i < 24; ++i) {
    EXPECT_NEAR(d.info.timestamps[i], i / 24.0, 1e-6) << i;
    EXPECT_GE(test::psnr_rgb(frames[i], d.frames[i]), kMp4MinPsnrGradient) << i;
  }
}

TEST(write_mp4, odd_sizes_are_padded_right_and_bottom_with_the_background) {
  const std::string dir = video_scratch("mp4_odd");
  auto frames = synthetic_frames(4, 65, 47, false);
  video::Mp4Options o;
  o.background = {0, 0, 0};
  video::write_mp4(dir + "/a.mp4", frames, o);
  const auto d = video::decode_video(dir + "/a.mp4");
  ASSERT_EQ(d.info.width, 66);
  ASSERT_EQ(d.info.height, 48);
  ASSERT_EQ(d.frames.size(), 4u);
  // The padding column and row are (nearly) black; the picture is where it was.
  double pad = 0;
  int n = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 66; ++x)
      if (x == 65 || y == 47) {
        for (int c = 0; c < 3; ++c) pad += d.frames[0].pixels[(static_cast<size_t>(y) * 66 + x) * 4 + c];
        n += 3;
      }
  EXPECT_LE(pad / n, 12);
  imageio::ImageRgba8 cropped;
  cropped.width = 65, cropped.height = 47;
  for (int y = 0; y < 47; ++y)
    cropped.pixels.insert(cropped.pixels.end(), d.frames[0].pixels.begin() + static_cast<size_t>(y) * 66 * 4,
                          d.frames[0].pixels.begin() + (static_cast<size_t>(y) * 66 + 65) * 4);
  EXPECT_GE(test::psnr_rgb(test::over_color(frames[0], 0, 0, 0), cropped), kMp4MinPsnr - 2);
}

TEST(write_mp4, moov_comes_before_mdat_so_browsers_can_stream) {
  const std::string dir = video_scratch("mp4_faststart");
  video::write_mp4(dir + "/a.mp4", test::flat_frames(6, 32, 32), {});
  const std::string bytes = core::read_file(dir + "/a.mp4");
  const size_t moov = bytes.find("moov"), mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);
}

TEST(write_mp4, bad_requests_and_unwritable_paths_are_errors_that_leave_no_file) {
  const std::string dir = video_scratch("mp4_errors");
  const auto frames = test::flat_frames(2, 8, 8);
  video::Mp4Options o;
  EXPECT_THROW(video::write_mp4(dir + "/x.mp4", {}, o), Error);
  auto mixed = frames;
  mixed[1] = test::flat_frames(1, 10, 8)[0];
  EXPECT_THROW(video::write_mp4(dir + "/x.mp4", mixed, o), Error);
  o.fps = 0;
  EXPECT_THROW(video::write_mp4(dir + "/x.mp4", frames, o), Error);
  o.fps = 24;
  o.crf = 60;
  EXPECT_THROW(video::write_mp4(dir + "/x.mp4", frames, o), Error);
  o.crf = 18;
  o.preset = "warp9";
  try {
    video::write_mp4(dir + "/x.mp4", frames, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("warp9"), std::string::npos);
  }
  EXPECT_TRUE(files_in(dir).empty());
  try {
    video::write_mp4(dir + "/missing/x.mp4", frames, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find(dir + "/missing/x.mp4"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(files_in(dir).empty());
}
