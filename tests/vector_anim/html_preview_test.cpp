#include "aniclipart/vector_anim/html_preview.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "test_animations.h"

namespace aniclipart::vector_anim {
namespace {

constexpr int kFrames = 6;

VectorAnimation dancer() {
  return test::sine_bend_animation(test::load_fitted(test::clipart_files()[0], 128), kFrames, 8);
}

PreviewOverlay overlay_for(const VectorAnimation& a) {
  PreviewOverlay o;
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const svg::Vec2 k0 = test::bend({40, 30}, a.frames[0], static_cast<int>(f), kFrames);
    const svg::Vec2 k1 = test::bend({64, 90}, a.frames[0], static_cast<int>(f), kFrames);
    o.keypoints_per_frame.push_back({k0, k1});
  }
  o.bones = {{0, 1}};
  o.layer_triangles = {{{0, 1, 2}}};
  o.layer_vertices_per_frame = {std::vector<std::vector<svg::Vec2>>(a.frames.size(), {{10, 10}, {50, 10}, {30, 40}})};
  for (int k = 0; k < 2; ++k) {
    std::vector<svg::Vec2> t;
    for (const auto& kp : o.keypoints_per_frame) t.push_back(kp[static_cast<size_t>(k)]);
    o.trajectories.push_back(t);
  }
  return o;
}

TEST(html_preview, is_self_contained_and_holds_every_frame) {
  const VectorAnimation a = dancer();
  const std::string h = html_preview(a, overlay_for(a));
  EXPECT_EQ(h.find("http://"), std::string::npos);
  EXPECT_EQ(h.find("https://"), std::string::npos);
  EXPECT_EQ(h.find("src="), std::string::npos);
  EXPECT_EQ(h.find("<link"), std::string::npos);
  EXPECT_NE(h.find("data-frames=\"6\""), std::string::npos);
  // Every path's d animation has one value per frame.
  const std::regex values("attributeName=\"d\" values=\"([^\"]*)\"");
  int paths = 0;
  for (auto it = std::sregex_iterator(h.begin(), h.end(), values); it != std::sregex_iterator(); ++it, ++paths) {
    const std::string v = (*it)[1];
    EXPECT_EQ(std::count(v.begin(), v.end(), ';'), kFrames - 1);
  }
  EXPECT_EQ(paths, static_cast<int>(a.frames[0].paths.size()));
  for (const char* id : {"id=\"play\"", "id=\"scrub\"", "id=\"counter\"", "id=\"fps\"", "id=\"show-mesh\"",
                         "id=\"show-keypoints\"", "id=\"show-bones\"", "id=\"show-trajectories\""})
    EXPECT_NE(h.find(id), std::string::npos) << id;
  EXPECT_NE(h.find("max=\"5\""), std::string::npos);
}

TEST(html_preview, rejects_an_overlay_for_another_frame_count) {
  const VectorAnimation a = dancer();
  PreviewOverlay o = overlay_for(a);
  o.keypoints_per_frame.pop_back();
  EXPECT_NE(test::error_of([&] { html_preview(a, o); }).find("keypoints for 5 frames, the animation has 6"),
            std::string::npos);
  o = overlay_for(a);
  o.bones = {{0, 2}};
  EXPECT_NE(test::error_of([&] { html_preview(a, o); }).find("bone 0 refers to keypoint 2 of 2"), std::string::npos);
  o = overlay_for(a);
  o.layer_triangles[0][0][2] = 3;
  EXPECT_NE(test::error_of([&] { html_preview(a, o); }).find("triangle 0 refers to vertex 3 of 3"),
            std::string::npos);
}

// The page runs in headless Chromium: its script reads the frame count off the SVG animation,
// shows the frame counter and draws the overlay.
TEST(html_preview, runs_in_chromium_and_finds_every_frame) {
  if (test::chromium().empty()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  const VectorAnimation a = dancer();
  const std::string dir = test::scratch("preview");
  const std::string page = dir + "/preview.html";
  write_html_preview(page, a, overlay_for(a));
  const std::string dom = dir + "/dom.html";
  const int rc = test::run(test::chromium() + " --headless --no-sandbox --disable-gpu --user-data-dir=" + dir +
                           "/profile --virtual-time-budget=500 --dump-dom file://" + page + " >" + dom + " 2>/dev/null");
  ASSERT_EQ(rc, 0);
  const std::string text = core::read_file(dom);
  EXPECT_NE(text.find("data-loaded-frames=\"6\""), std::string::npos) << text.substr(0, 2000);
  // The page plays while the browser's virtual time runs: any frame of 6 may be showing.
  EXPECT_TRUE(std::regex_search(text, std::regex("frame [1-6] / 6<"))) << text.substr(0, 2000);
  EXPECT_NE(text.find("class=\"keypoint\""), std::string::npos);  // the overlay was drawn
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aniclipart::vector_anim
