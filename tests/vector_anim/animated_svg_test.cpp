#include "aniclipart/vector_anim/animated_svg.h"

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"
#include "test_animations.h"

namespace aniclipart::vector_anim {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

std::vector<double> numbers(const std::string& s) {
  std::vector<double> out;
  std::istringstream in(s);
  double v;
  while (in >> v) out.push_back(v);
  return out;
}

// A 3-frame animation of one square with a gradient fill and a solid stroke.
VectorAnimation square_animation(const std::vector<svg::Affine>& gradient_maps) {
  VectorAnimation a;
  a.fps = 10;
  for (size_t f = 0; f < gradient_maps.size(); ++f) {
    svg::Scene s;
    s.width = 40;
    s.height = 30;
    svg::Path p;
    p.id = "square";
    const double o = static_cast<double>(f);
    p.contours.push_back({{{5 + o, 5}, {10, 5}, {15, 5}, {20, 5}, {20, 10}, {20, 15}, {20, 20 + o}}, true});
    p.fill.kind = svg::Paint::Kind::Gradient;
    p.fill.gradient.type = svg::Gradient::Type::Linear;
    p.fill.gradient.p0 = {0, 0};
    p.fill.gradient.p1 = {1, 0};
    p.fill.gradient.stops = {{0, {1, 0, 0, 1}}, {1, {0, 0, 1, 1}}};
    p.fill.gradient.to_canvas = gradient_maps[f];
    p.stroke.kind = svg::Paint::Kind::Solid;
    p.stroke.color = {0, 0, 0, 1};
    s.paths.push_back(p);
    a.frames.push_back(s);
  }
  return a;
}

TEST(animated_svg, one_discrete_d_animation_per_path_with_matching_key_times) {
  const std::vector<svg::Affine> same(3, svg::Affine{20, 0, 0, 20, 3, 4});
  const VectorAnimation a = square_animation(same);
  const std::string text = animated_svg(a);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(text.c_str()));
  const auto anims = doc.select_nodes("//path/animate[@attributeName='d']");
  ASSERT_EQ(anims.size(), 1u);
  const pugi::xml_node an = anims.first().node();
  EXPECT_STREQ(an.attribute("calcMode").value(), "discrete");
  EXPECT_STREQ(an.attribute("dur").value(), "0.3s");
  EXPECT_STREQ(an.attribute("repeatCount").value(), "indefinite");
  EXPECT_EQ(split(an.attribute("values").value(), ';').size(), 3u);
  EXPECT_EQ(std::string(an.attribute("keyTimes").value()), "0;0.3333333333333333;0.6666666666666666");
  EXPECT_EQ(split(an.attribute("values").value(), ';')[1], svg::path_data(a.frames[1].paths[0].contours));
  // A gradient whose geometry does not change is not animated.
  EXPECT_EQ(doc.select_nodes("//animateTransform").size(), 0u);
}

TEST(animated_svg, linear_mode_loops_back_to_the_first_frame) {
  const VectorAnimation a = square_animation(std::vector<svg::Affine>(3, svg::Affine{20, 0, 0, 20, 3, 4}));
  AnimatedSvgOptions o;
  o.interpolation = Interpolation::Linear;
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(animated_svg(a, o).c_str()));
  const pugi::xml_node an = doc.select_node("//path/animate").node();
  EXPECT_STREQ(an.attribute("calcMode").value(), "linear");
  const auto values = split(an.attribute("values").value(), ';');
  const auto keys = split(an.attribute("keyTimes").value(), ';');
  ASSERT_EQ(values.size(), 4u);
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(values.front(), values.back());
  EXPECT_EQ(keys.front(), "0");
  EXPECT_EQ(keys.back(), "1");
}

TEST(animated_svg, static_document_is_frame_zero) {
  const VectorAnimation a = square_animation(std::vector<svg::Affine>(3, svg::Affine{20, 0, 0, 20, 3, 4}));
  AnimatedSvgOptions o;
  o.decimals = -1;
  const svg::Scene back = svg::read_svg_string(animated_svg(a, o), "animated.svg");
  ASSERT_EQ(back.paths.size(), 1u);
  ASSERT_EQ(back.paths[0].contours.size(), 1u);
  const auto& pts = back.paths[0].contours[0].points;
  const auto& want = a.frames[0].paths[0].contours[0].points;
  ASSERT_EQ(pts.size(), want.size());
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_TRUE(pts[i] == want[i]) << i;
  EXPECT_EQ(back.paths[0].fill.kind, svg::Paint::Kind::Gradient);
  EXPECT_TRUE(back.paths[0].fill.gradient.to_canvas == a.frames[0].paths[0].fill.gradient.to_canvas);
}

TEST(animated_svg, gradient_transform_decomposition_is_exact_at_frame_times) {
  // A rotation past 180°, a shear with a reflection, a non-uniform scale.
  const svg::Affine r{-20 * std::cos(0.1), -20 * std::sin(0.1), 20 * std::sin(0.1), -20 * std::cos(0.1), 30, 2};
  const std::vector<svg::Affine> maps = {{20, 0, 0, 20, 3, 4}, r, {3, 7, 12, -2, -5, 9}, {0.5, 0, 0, 40, 1, 1}};
  const VectorAnimation a = square_animation(maps);
  for (Interpolation mode : {Interpolation::Hold, Interpolation::Linear}) {
    AnimatedSvgOptions o;
    o.interpolation = mode;
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_string(animated_svg(a, o).c_str()));
    const auto nodes = doc.select_nodes("//linearGradient/animateTransform");
    ASSERT_EQ(nodes.size(), 4u);
    std::vector<std::vector<std::string>> values;
    std::vector<std::string> types;
    for (const auto& n : nodes) {
      types.push_back(n.node().attribute("type").value());
      values.push_back(split(n.node().attribute("values").value(), ';'));
      EXPECT_EQ(values.back().size(), maps.size() + (mode == Interpolation::Linear ? 1 : 0));
      EXPECT_EQ(std::string(n.node().attribute("additive").value()), types.size() == 1 ? "" : "sum");
    }
    EXPECT_EQ(types, (std::vector<std::string>{"translate", "rotate", "skewX", "scale"}));
    for (size_t f = 0; f <= maps.size(); ++f) {
      if (f == maps.size() && mode == Interpolation::Hold) break;
      const auto t = numbers(values[0][f]), rot = numbers(values[1][f]), k = numbers(values[2][f]),
                 s = numbers(values[3][f]);
      const double th = rot[0] * M_PI / 180;
      const svg::Affine m = svg::Affine::translate(t[0], t[1]) *
                            svg::Affine{std::cos(th), std::sin(th), -std::sin(th), std::cos(th), 0, 0} *
                            svg::Affine{1, 0, std::tan(k[0] * M_PI / 180), 1, 0, 0} *
                            svg::Affine::scale(s[0], s.size() > 1 ? s[1] : s[0]);
      const svg::Affine& want = maps[f % maps.size()];
      EXPECT_NEAR(m.a, want.a, 1e-9) << f;
      EXPECT_NEAR(m.b, want.b, 1e-9) << f;
      EXPECT_NEAR(m.c, want.c, 1e-9) << f;
      EXPECT_NEAR(m.d, want.d, 1e-9) << f;
      EXPECT_NEAR(m.e, want.e, 1e-9) << f;
      EXPECT_NEAR(m.f, want.f, 1e-9) << f;
    }
  }
}

TEST(animated_svg, singular_gradient_transform_is_a_usage_error) {
  const VectorAnimation a = square_animation({{20, 0, 0, 20, 3, 4}, {0, 0, 0, 0, 1, 1}});
  try {
    animated_svg(a);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("frame 1, path 0: singular fill gradient transform"), std::string::npos);
  }
}

TEST(animated_svg, background_is_a_rect_under_the_paths) {
  VectorAnimation a = square_animation(std::vector<svg::Affine>(2, svg::Affine{20, 0, 0, 20, 3, 4}));
  a.background = svg::Rgba{1, 1, 1, 1};
  const std::string t = animated_svg(a);
  const size_t rect = t.find("<rect"), path = t.find("<path");
  ASSERT_NE(rect, std::string::npos);
  EXPECT_LT(rect, path);
}

TEST(write_animated_svg, unwritable_path_is_bad_input_naming_it) {
  const VectorAnimation a = square_animation(std::vector<svg::Affine>(2, svg::Affine{20, 0, 0, 20, 3, 4}));
  try {
    write_animated_svg("/nonexistent-dir/x.svg", a);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.svg"), std::string::npos);
  }
}

TEST(write_frame_svgs, one_static_svg_per_frame_that_reads_back_to_the_frame) {
  const VectorAnimation a = square_animation({{20, 0, 0, 20, 3, 4}, {2, 1, 0, 20, 3, 4}, {20, 0, 0, 2, 3, 4}});
  const std::string dir = test::scratch("frames") + "/sub";
  const auto files = write_frame_svgs(dir, a);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(std::filesystem::path(files[2]).filename(), "frame_0002.svg");
  for (size_t f = 0; f < files.size(); ++f) {
    const svg::Scene s = svg::read_svg_file(files[f]);
    ASSERT_EQ(s.paths.size(), 1u);
    EXPECT_TRUE(s.paths[0].contours[0].points == a.frames[f].paths[0].contours[0].points) << f;
    EXPECT_TRUE(s.paths[0].fill.gradient.to_canvas == a.frames[f].paths[0].fill.gradient.to_canvas) << f;
  }
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

// The acceptance check: the animated SVG of three clipart, sampled in headless Chromium at frame
// times (Hold: the middle of each frame; Linear: the frame times themselves), matches our own
// render of each frame. Threshold: mean absolute RGB difference over white ≤ 2/255 per frame
// (anti-aliasing differences between Skia and our area coverage; measured ≤ 1.3/255). The layered
// twemoji has half its paths in an opacity group.
TEST(animated_svg, chromium_playback_matches_our_frames) {
  if (test::chromium().empty()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  constexpr int kFrames = 8, kCell = 96;
  constexpr double kFps = 8;
  std::vector<VectorAnimation> anims;
  for (const std::string& file : test::clipart_files())
    anims.push_back(test::sine_bend_animation(test::load_fitted(file, kCell), kFrames, kFps));
  test::add_opacity_group(anims.back(), 0.6f);
  // Rows: clipart × {hold, linear}; columns: frames.
  std::string html = "<!DOCTYPE html><html><head><style>body{margin:0;background:#fff}"
                     "div{position:absolute;width:96px;height:96px;overflow:hidden}svg{display:block}</style></head><body>";
  for (size_t c = 0; c < anims.size(); ++c)
    for (int mode = 0; mode < 2; ++mode) {
      AnimatedSvgOptions o;
      o.interpolation = mode ? Interpolation::Linear : Interpolation::Hold;
      for (int f = 0; f < kFrames; ++f) {
        o.id_prefix = "c" + std::to_string(c) + "m" + std::to_string(mode) + "f" + std::to_string(f) + "-";
        std::string svg = animated_svg(anims[c], o);
        svg.erase(0, svg.find("<svg"));
        const double t = (f + (mode ? 0.0 : 0.5)) / kFps;
        html += "<div style=\"left:" + std::to_string(f * kCell) + "px;top:" +
                std::to_string((2 * c + mode) * kCell) + "px\" data-t=\"" + std::to_string(t) + "\">" + svg + "</div>";
      }
    }
  html += "<script>for (const s of document.querySelectorAll('svg')) { s.pauseAnimations(); "
          "s.setCurrentTime(+s.parentNode.dataset.t); }</script></body></html>";
  const std::string dir = test::scratch("chromium_svg");
  core::write_file_atomic(dir + "/page.html", html);
  const imageio::ImageRgba8 shot =
      test::chromium_screenshot(dir + "/page.html", kFrames * kCell, static_cast<int>(anims.size()) * 2 * kCell, dir + "/shot.png");
  double worst = 0, shifted = 0;
  for (size_t c = 0; c < anims.size(); ++c)
    for (int mode = 0; mode < 2; ++mode)
      for (int f = 0; f < kFrames; ++f) {
        const svg::Scene& s = anims[c].frames[static_cast<size_t>(f)];
        const test::RgbImage ours = test::render_ours(s);
        const test::RgbImage theirs =
            test::crop(shot, f * kCell, static_cast<int>(2 * c + mode) * kCell, ours.width, ours.height);
        const double d = test::mean_abs_diff(ours, theirs);
        worst = std::max(worst, d);
        EXPECT_LE(d, 2.0 / 255) << test::clipart_files()[c] << (mode ? " linear" : " hold") << " frame " << f;
        if (mode == 0 && f == 2) {
          // The check can fail: the frame half a loop away differs by more than the threshold.
          const test::RgbImage other = test::render_ours(anims[c].frames[(f + kFrames / 2) % kFrames]);
          shifted = std::max(shifted, test::mean_abs_diff(other, theirs));
        }
      }
  RecordProperty("worst_mean_abs_diff_255", std::to_string(worst * 255));
  std::printf("chromium vs ours: worst mean abs diff %.3f/255; a frame half a loop away: %.3f/255\n", worst * 255,
              shifted * 255);
  EXPECT_GT(shifted, 2.0 / 255);
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aniclipart::vector_anim
