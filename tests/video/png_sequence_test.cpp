#include "aniclipart/video/png_sequence.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "video_test_frames.h"

using namespace aniclipart;
using test::files_in;
using test::video_scratch;

TEST(write_png_sequence, directory_gets_numbered_frames_that_read_back_exactly) {
  const std::string dir = video_scratch("pngseq_dir");
  const auto frames = test::synthetic_frames(3, 40, 30, false);
  const auto paths = video::write_png_sequence(dir + "/frames", frames);
  ASSERT_EQ(paths.size(), 3u);
  EXPECT_EQ(paths[2], dir + "/frames/frame_0002.png");
  EXPECT_EQ(files_in(dir + "/frames"), (std::vector<std::string>{"frame_0000.png", "frame_0001.png", "frame_0002.png"}));
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(imageio::read_png(paths[i]).pixels, frames[i].pixels);
}

TEST(write_png_sequence, printf_pattern_is_expanded_with_the_frame_index) {
  const std::string dir = video_scratch("pngseq_pattern");
  const auto frames = test::flat_frames(2, 8, 8);
  EXPECT_EQ(video::write_png_sequence(dir + "/out_%03d.png", frames),
            (std::vector<std::string>{dir + "/out_000.png", dir + "/out_001.png"}));
  EXPECT_EQ(video::write_png_sequence(dir + "/p%%_%d.png", frames),
            (std::vector<std::string>{dir + "/p%_0.png", dir + "/p%_1.png"}));
  EXPECT_EQ(imageio::read_png(dir + "/p%_1.png").pixels, frames[1].pixels);
}

TEST(write_png_sequence, bad_patterns_are_usage_errors) {
  const std::string dir = video_scratch("pngseq_bad");
  const auto frames = test::flat_frames(1, 4, 4);
  for (const std::string p : {"/a_%s.png", "/a_%d_%d.png", "/a_%5x.png", "/a_%"}) {
    try {
      video::write_png_sequence(dir + p, frames);
      FAIL() << p;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage) << p;
    }
  }
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(write_png_sequence, unwritable_target_and_no_frames_are_errors) {
  const std::string dir = video_scratch("pngseq_errors");
  EXPECT_THROW(video::write_png_sequence(dir + "/f", {}), Error);
  core::write_file_atomic(dir + "/file", "x");
  try {
    video::write_png_sequence(dir + "/file", test::flat_frames(1, 4, 4));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(video::write_png_sequence(dir + "/missing/sub", test::flat_frames(1, 4, 4)), Error);
  EXPECT_THROW(video::write_png_sequence(dir + "/missing/f_%d.png", test::flat_frames(1, 4, 4)), Error);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"file"}));
}
