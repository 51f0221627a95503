#include "aniclipart/video/frames.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/core/error.h"

using namespace aniclipart;
using video::frame_boundaries;

namespace {
imageio::ImageRgba8 image(int w, int h, uint8_t fill = 0) {
  imageio::ImageRgba8 f;
  f.width = w, f.height = h;
  f.pixels.assign(static_cast<size_t>(w) * h * 4, fill);
  return f;
}
}  // namespace

TEST(check_frames, accepts_frames_of_one_size) {
  EXPECT_NO_THROW(video::check_frames({image(3, 2), image(3, 2)}, "f", "out.gif"));
}

TEST(check_frames, no_frames_is_a_usage_error_naming_the_output) {
  try {
    video::check_frames({}, "write_gif", "out.gif");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("out.gif"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no frames"), std::string::npos);
  }
}

TEST(check_frames, mixed_sizes_name_the_frame) {
  try {
    video::check_frames({image(3, 2), image(3, 2), image(4, 2)}, "write_gif", "out.gif");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("frame 2 is 4x2 but frame 0 is 3x2"), std::string::npos) << e.what();
  }
}

TEST(check_frames, empty_size_and_short_pixel_buffer_are_refused) {
  EXPECT_THROW(video::check_frames({image(0, 2)}, "f", "o"), Error);
  auto bad = image(3, 2);
  bad.pixels.pop_back();
  EXPECT_THROW(video::check_frames({bad}, "f", "o"), Error);
}

TEST(check_fps, zero_negative_and_nan_are_usage_errors) {
  EXPECT_NO_THROW(video::check_fps(0.5, "f"));
  for (double fps : {0.0, -8.0, std::nan("")}) {
    try {
      video::check_fps(fps, "write_mp4");
      FAIL() << fps;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage);
      EXPECT_NE(std::string(e.what()).find("fps must be > 0"), std::string::npos);
    }
  }
}

TEST(composite_over, blends_straight_alpha_over_the_background) {
  imageio::ImageRgba8 f = image(2, 1);
  f.pixels = {255, 0, 0, 255, 0, 0, 255, 128};
  const auto rgb = video::composite_over(f, video::Rgb8{255, 255, 255});
  EXPECT_EQ(rgb, (std::vector<uint8_t>{255, 0, 0, 127, 127, 255}));
  const auto over_black = video::composite_over(f, video::Rgb8{0, 0, 0});
  EXPECT_EQ(over_black, (std::vector<uint8_t>{255, 0, 0, 0, 0, 128}));
}

TEST(frame_boundaries, eight_fps_in_centiseconds_alternates_13_12) {
  EXPECT_EQ(frame_boundaries(4, 8, 100), (std::vector<int64_t>{0, 13, 25, 38, 50}));
}

TEST(frame_boundaries, total_is_exact_for_non_integer_tick_durations) {
  const auto b = frame_boundaries(48, 24, 100);  // 4.1667 cs per frame
  EXPECT_EQ(b.back(), 200);
  for (size_t i = 0; i + 1 < b.size(); ++i) {
    EXPECT_GE(b[i + 1] - b[i], 4);
    EXPECT_LE(b[i + 1] - b[i], 5);
  }
  EXPECT_EQ(frame_boundaries(3, 30, 1000), (std::vector<int64_t>{0, 33, 67, 100}));
}
