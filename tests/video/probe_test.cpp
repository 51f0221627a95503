#include "aniclipart/video/probe.h"

#include <gtest/gtest.h>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/video/gif.h"
#include "aniclipart/video/webp.h"
#include "video_test_frames.h"

using namespace aniclipart;
using test::video_scratch;

TEST(probe_video, missing_file_is_bad_input_naming_it) {
  try {
    video::probe_video("/nonexistent/anim.mp4");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/anim.mp4"), std::string::npos);
  }
}

TEST(probe_video, a_text_file_and_a_truncated_webp_are_bad_input) {
  const std::string dir = video_scratch("probe_bad");
  core::write_file_atomic(dir + "/notes.mp4", "this is not a video, just some text\n");
  try {
    video::probe_video(dir + "/notes.mp4");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("notes.mp4"), std::string::npos);
  }
  video::write_webp(dir + "/a.webp", test::flat_frames(3, 16, 16), {});
  const std::string bytes = core::read_file(dir + "/a.webp");
  core::write_file_atomic(dir + "/cut.webp", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(video::probe_video(dir + "/cut.webp"), Error);
}

TEST(probe_video, counts_decoded_frames_and_agrees_with_decode_frames) {
  const std::string dir = video_scratch("probe_count");
  const auto frames = test::flat_frames(7, 20, 12);
  video::write_gif(dir + "/a.gif", frames, {});
  const auto info = video::probe_video(dir + "/a.gif");
  EXPECT_EQ(info.frame_count, 7);
  EXPECT_EQ(info.timestamps.size(), 7u);
  EXPECT_EQ(info.durations.size(), 7u);
  EXPECT_EQ(info.loop, -1);
  const auto decoded = video::decode_frames(dir + "/a.gif");
  ASSERT_EQ(decoded.size(), 7u);
  EXPECT_EQ(decoded[0].width, 20);
  EXPECT_EQ(decoded[0].height, 12);
}
