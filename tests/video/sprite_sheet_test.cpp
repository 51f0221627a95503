#include "aniclipart/video/sprite_sheet.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "video_test_frames.h"

using namespace aniclipart;
using test::files_in;
using test::video_scratch;

TEST(write_sprite_sheet, frames_are_placed_row_by_row_and_described_in_json) {
  const std::string dir = video_scratch("sprite");
  const auto frames = test::synthetic_frames(5, 20, 10, false);
  video::SpriteSheetOptions o;
  o.columns = 2;
  o.padding = 1;
  o.fps = 24;
  const std::string text = video::write_sprite_sheet(dir + "/sheet.png", frames, o);
  EXPECT_EQ(core::read_file(dir + "/sheet.json"), text);
  const auto json = nlohmann::json::parse(text);
  const auto sheet = imageio::read_png(dir + "/sheet.png");
  EXPECT_EQ(sheet.width, 1 + 2 * 21);
  EXPECT_EQ(sheet.height, 1 + 3 * 11);
  EXPECT_EQ(json["meta"]["size"]["w"], sheet.width);
  EXPECT_EQ(json["meta"]["image"], "sheet.png");
  EXPECT_EQ(json["meta"]["frame_count"], 5);
  EXPECT_EQ(json["meta"]["fps"], 24.0);
  ASSERT_EQ(json["frames"].size(), 5u);
  int total_ms = 0;
  for (int i = 0; i < 5; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "frame_%04d", i);
    const auto& r = json["frames"][name]["frame"];
    EXPECT_EQ(r["x"], 1 + (i % 2) * 21) << i;
    EXPECT_EQ(r["y"], 1 + (i / 2) * 11) << i;
    EXPECT_EQ(r["w"], 20);
    total_ms += json["frames"][name]["duration"].get<int>();
    const int x0 = r["x"], y0 = r["y"];
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 20; ++x)
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(sheet.pixels[((static_cast<size_t>(y0 + y)) * sheet.width + x0 + x) * 4 + c],
                    frames[i].pixels[(static_cast<size_t>(y) * 20 + x) * 4 + c]);
  }
  EXPECT_EQ(total_ms, 208);  // round(5 · 1000 / 24)
  // padding and the empty last cell are transparent
  EXPECT_EQ(sheet.pixels[3], 0);
  EXPECT_EQ(sheet.pixels[((static_cast<size_t>(1 + 2 * 11 + 5)) * sheet.width + 1 + 21 + 5) * 4 + 3], 0);
}

TEST(write_sprite_sheet, default_columns_make_a_near_square_grid_and_json_is_optional) {
  const std::string dir = video_scratch("sprite_default");
  video::SpriteSheetOptions o;
  o.write_json = false;
  const std::string text = video::write_sprite_sheet(dir + "/s.png", test::flat_frames(10, 4, 4), o);
  EXPECT_EQ(nlohmann::json::parse(text)["meta"]["columns"], 4);
  EXPECT_EQ(imageio::read_png(dir + "/s.png").width, 16);
  EXPECT_EQ(imageio::read_png(dir + "/s.png").height, 12);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"s.png"}));
}

TEST(write_sprite_sheet, bad_options_and_unwritable_paths_are_errors) {
  const std::string dir = video_scratch("sprite_errors");
  const auto frames = test::flat_frames(2, 4, 4);
  video::SpriteSheetOptions o;
  o.columns = -1;
  EXPECT_THROW(video::write_sprite_sheet(dir + "/s.png", frames, o), Error);
  o.columns = 0;
  o.padding = -2;
  EXPECT_THROW(video::write_sprite_sheet(dir + "/s.png", frames, o), Error);
  o.padding = 0;
  EXPECT_THROW(video::write_sprite_sheet(dir + "/s.png", {}, o), Error);
  o.fps = 0;
  EXPECT_THROW(video::write_sprite_sheet(dir + "/s.png", frames, o), Error);
  o.fps = 8;
  EXPECT_TRUE(files_in(dir).empty());
  try {
    video::write_sprite_sheet(dir + "/missing/s.png", frames, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  }
  EXPECT_TRUE(files_in(dir).empty());
}
