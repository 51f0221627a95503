#include "aniclipart/vector_anim/lottie.h"

#include <gtest/gtest.h>

#include <memory>
#include <zip.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "test_animations.h"

namespace aniclipart::vector_anim {
namespace {

using nlohmann::json;

svg::Path square(const std::string& id, double x0, double y0, double size, svg::Rgba color) {
  svg::Path p;
  p.id = id;
  const double x1 = x0 + size, y1 = y0 + size;
  // Straight sides as cubics (thirds), closed by drawing back to the start.
  const auto side = [](std::vector<svg::Vec2>& pts, svg::Vec2 a, svg::Vec2 b) {
    pts.push_back(a + (1.0 / 3) * (b - a));
    pts.push_back(a + (2.0 / 3) * (b - a));
    pts.push_back(b);
  };
  std::vector<svg::Vec2> pts{{x0, y0}};
  side(pts, {x0, y0}, {x1, y0});
  side(pts, {x1, y0}, {x1, y1});
  side(pts, {x1, y1}, {x0, y1});
  side(pts, {x0, y1}, {x0, y0});
  p.contours.push_back({pts, true});
  p.fill.kind = svg::Paint::Kind::Solid;
  p.fill.color = color;
  return p;
}

VectorAnimation two_squares(int frames) {
  VectorAnimation a;
  a.fps = 12;
  for (int f = 0; f < frames; ++f) {
    svg::Scene s;
    s.width = 64;
    s.height = 48;
    s.paths.push_back(square("red", 8 + f, 8, 30, {1, 0, 0, 1}));
    s.paths.push_back(square("blue", 24, 16, 30, {0, 0, 1, 1}));
    a.frames.push_back(s);
  }
  return a;
}

TEST(lottie_json, composition_timing_and_size_are_exact) {
  const json j = json::parse(lottie_json(two_squares(5)));
  EXPECT_EQ(j["fr"], 12);
  EXPECT_EQ(j["ip"], 0);
  EXPECT_EQ(j["op"], 5);
  EXPECT_EQ(j["w"], 64);
  EXPECT_EQ(j["h"], 48);
  EXPECT_EQ(j["ver"], 10000);
  for (const json& l : j["layers"]) {
    EXPECT_EQ(l["ty"], 4);
    EXPECT_EQ(l["ip"], 0);
    EXPECT_EQ(l["op"], 5);
  }
}

TEST(lottie_json, layers_are_in_reverse_paint_order) {
  const json j = json::parse(lottie_json(two_squares(2)));
  ASSERT_EQ(j["layers"].size(), 2u);
  EXPECT_EQ(j["layers"][0]["nm"], "blue");  // painted last in SVG = on top = layers[0]
  EXPECT_EQ(j["layers"][1]["nm"], "red");
}

TEST(lottie_json, hold_keyframes_per_frame_with_relative_tangents) {
  VectorAnimation a = two_squares(3);
  // Frame 1 of "blue": one curved first segment.
  auto& pts = a.frames[1].paths[1].contours[0].points;
  pts[1] = {30, 10};
  pts[2] = {50, 12};
  const json j = json::parse(lottie_json(a));
  const json& sh = j["layers"][0]["shapes"][0]["it"][0];
  EXPECT_EQ(sh["ty"], "sh");
  ASSERT_EQ(sh["ks"]["a"], 1);
  const json& keys = sh["ks"]["k"];
  ASSERT_EQ(keys.size(), 3u);
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(keys[f]["t"], f);
    EXPECT_EQ(keys[f]["h"], 1);
  }
  const json& bez = keys[1]["s"][0];
  EXPECT_EQ(bez["c"], true);
  // 1 + 3·4 points, closed back onto the start: 4 vertices, the closing segment's tangents on vertex 0.
  ASSERT_EQ(bez["v"].size(), 4u);
  EXPECT_EQ(bez["v"][0], json::array({24, 16}));
  EXPECT_EQ(bez["o"][0], json::array({6, -6}));    // (30,10) - (24,16)
  EXPECT_EQ(bez["v"][1], json::array({54, 16}));
  EXPECT_EQ(bez["i"][1], json::array({-4, -4}));   // (50,12) - (54,16)
  EXPECT_EQ(bez["i"][0], json::array({0, 10}));    // (24,26) - (24,16)
}

TEST(lottie_json, linear_mode_ends_on_frame_zero_at_op) {
  LottieOptions o;
  o.interpolation = Interpolation::Linear;
  const json j = json::parse(lottie_json(two_squares(4), o));
  const json& keys = j["layers"][1]["shapes"][0]["it"][0]["ks"]["k"];
  ASSERT_EQ(keys.size(), 5u);
  EXPECT_EQ(keys[4]["t"], 4);
  EXPECT_EQ(keys[4]["s"], keys[0]["s"]);
  EXPECT_FALSE(keys[0].contains("h"));
  EXPECT_EQ(keys[0]["o"]["x"], 0);
  EXPECT_EQ(keys[0]["i"]["x"], 1);
  // The path that does not move is static.
  EXPECT_EQ(j["layers"][0]["shapes"][0]["it"][0]["ks"]["a"], 0);
}

TEST(lottie_json, strokes_fill_rule_dashes_and_opacity) {
  VectorAnimation a = two_squares(2);
  for (svg::Scene& s : a.frames) {
    svg::Path& p = s.paths[0];
    p.stroke.kind = svg::Paint::Kind::Solid;
    p.stroke.color = {0, 1, 0, 0.5f};
    p.stroke.opacity = 0.5f;
    p.stroke_style.width = 3;
    p.stroke_style.cap = svg::LineCap::Round;
    p.stroke_style.join = svg::LineJoin::Bevel;
    p.stroke_style.miter_limit = 7;
    p.stroke_style.dashes = {4, 2, 1};
    p.fill_rule = svg::FillRule::EvenOdd;
    s.opacity_groups.push_back({"g", 0.5f, -1});
    p.opacity_group = 0;
  }
  const json j = json::parse(lottie_json(a));
  // The opacity group is a precomposition layer with the group's opacity.
  const json& group = j["layers"][1];
  EXPECT_EQ(group["ty"], 0);
  EXPECT_EQ(group["ks"]["o"]["k"], 50);
  ASSERT_EQ(j["assets"].size(), 1u);
  EXPECT_EQ(group["refId"], j["assets"][0]["id"]);
  const json& layer = j["assets"][0]["layers"][0];
  EXPECT_EQ(layer["ks"]["o"]["k"], 100);
  const json& it = layer["shapes"][0]["it"];
  ASSERT_EQ(it.size(), 4u);  // sh, st, fl, tr: the stroke above the fill
  EXPECT_EQ(it[1]["ty"], "st");
  EXPECT_EQ(it[2]["ty"], "fl");
  EXPECT_EQ(it[3]["ty"], "tr");
  EXPECT_EQ(it[1]["o"]["k"], 25);
  EXPECT_EQ(it[1]["w"]["k"], 3);
  EXPECT_EQ(it[1]["lc"], 2);
  EXPECT_EQ(it[1]["lj"], 3);
  EXPECT_EQ(it[1]["ml"], 7);
  ASSERT_EQ(it[1]["d"].size(), 7u);  // an odd dash list repeats: 4 2 1 4 2 1, then the offset
  EXPECT_EQ(it[1]["d"][3]["n"], "g");
  EXPECT_EQ(it[1]["d"][3]["v"]["k"], 4);
  EXPECT_EQ(it[1]["d"][6]["n"], "o");
  EXPECT_EQ(it[2]["r"], 2);
  EXPECT_EQ(it[2]["c"]["k"], json::array({1, 0, 0, 1}));
}

// t(q) of Lottie's linear gradient from s and e.
double lottie_t(const json& s, const json& e, svg::Vec2 q) {
  const svg::Vec2 sv{s[0].get<double>(), s[1].get<double>()}, ev{e[0].get<double>(), e[1].get<double>()};
  return dot(q - sv, ev - sv) / dot(ev - sv, ev - sv);
}

TEST(lottie_json, linear_gradient_points_follow_any_affine_exactly) {
  VectorAnimation a = two_squares(2);
  const std::vector<svg::Affine> maps = {{20, 0, 0, 20, 3, 4}, {12, 7, -9, 3, 5, -2}};
  for (size_t f = 0; f < 2; ++f) {
    svg::Paint& fill = a.frames[f].paths[0].fill;
    fill.kind = svg::Paint::Kind::Gradient;
    fill.gradient.p0 = {0.1, 0.2};
    fill.gradient.p1 = {0.9, 0.5};
    fill.gradient.stops = {{0, {1, 0, 0, 1}}, {1, {0, 0, 1, 0.5f}}};
    fill.gradient.to_canvas = maps[f];
  }
  LottieOptions o;
  o.decimals = -1;
  const json j = json::parse(lottie_json(a, o));
  const json& gf = j["layers"][1]["shapes"][0]["it"][1];
  ASSERT_EQ(gf["ty"], "gf");
  EXPECT_EQ(gf["t"], 1);
  EXPECT_EQ(gf["g"]["p"], 2);
  EXPECT_EQ(gf["g"]["k"]["k"], json::parse("[0,1,0,0,1,0,0,1,0,1,1,0.5]"));
  ASSERT_EQ(gf["s"]["a"], 1);
  for (size_t f = 0; f < 2; ++f) {
    const svg::Gradient& g = a.frames[f].paths[0].fill.gradient;
    for (const svg::Vec2 q : {svg::Vec2{3, 4}, svg::Vec2{17, -5}, svg::Vec2{40, 33}}) {
      const svg::Vec2 u = g.to_canvas.inverse().apply(q);
      const double want = dot(u - g.p0, g.p1 - g.p0) / dot(g.p1 - g.p0, g.p1 - g.p0);
      EXPECT_NEAR(lottie_t(gf["s"]["k"][f]["s"], gf["e"]["k"][f]["s"], q), want, 1e-9) << f;
    }
  }
}

TEST(lottie_json, gradient_strokes_and_radial_gradients) {
  VectorAnimation a = two_squares(2);
  for (size_t f = 0; f < 2; ++f) {
    svg::Path& p = a.frames[f].paths[1];
    p.stroke.kind = svg::Paint::Kind::Gradient;
    p.stroke.gradient.p1 = {1, 0};
    p.stroke.gradient.stops = {{0, {1, 0, 0, 1}}, {1, {0, 1, 0, 1}}};
    p.stroke.gradient.to_canvas = {30, 0, 0, 30, 24.0 + f, 16};
    p.stroke_style.width = 2;
    p.fill.kind = svg::Paint::Kind::Gradient;
    p.fill.gradient.type = svg::Gradient::Type::Radial;
    p.fill.gradient.center = {0.5, 0.5};
    p.fill.gradient.focal = {0.6, 0.5};
    p.fill.gradient.radius = 0.5;
    p.fill.gradient.stops = {{0, {1, 1, 1, 1}}, {1, {0, 0, 0, 1}}};
    // A rotation by 90° and scale 30 (a similarity): the circle stays a circle.
    p.fill.gradient.to_canvas = {0, 30, -30, 0, 54.0 + f, 16};
  }
  const json j = json::parse(lottie_json(a));
  const json& it = j["layers"][0]["shapes"][0]["it"];
  ASSERT_EQ(it.size(), 4u);
  EXPECT_EQ(it[1]["ty"], "gs");
  EXPECT_EQ(it[1]["w"]["k"], 2);
  EXPECT_EQ(it[1]["t"], 1);
  EXPECT_EQ(it[1]["s"]["k"][1]["s"], json::array({25, 16}));
  EXPECT_EQ(it[1]["e"]["k"][1]["s"], json::array({55, 16}));
  const json& gf = it[2];
  EXPECT_EQ(gf["ty"], "gf");
  EXPECT_EQ(gf["t"], 2);
  // Centre M(0.5, 0.5) = (54 - 15, 16 + 15) in frame 0; radius 15; focal 0.2 r away along M(1, 0) = +y.
  EXPECT_EQ(gf["s"]["k"][0]["s"], json::array({39, 31}));
  EXPECT_EQ(gf["e"]["k"][0]["s"], json::array({39, 46}));
  EXPECT_EQ(gf["h"]["k"], 20);
}

TEST(lottie_json, composition_size_option_scales_the_content) {
  VectorAnimation a = two_squares(2);
  for (svg::Scene& s : a.frames) {
    s.paths[1].stroke.kind = svg::Paint::Kind::Solid;
    s.paths[1].stroke.color = {0, 1, 0, 1};
    s.paths[1].stroke_style.width = 3;
    s.opacity_groups.push_back({"g", 0.7f, -1});
    s.paths[0].opacity_group = 0;
  }
  LottieOptions o;
  o.width = 128;
  o.height = 72;
  const std::string text = lottie_json(a, o);
  const json j = json::parse(text);
  EXPECT_EQ(j["w"], 128);
  EXPECT_EQ(j["h"], 72);
  const test::RgbImage theirs = test::render_rlottie(text, 1, 128, 72);
  const raster::RenderOptions ro = raster::fit_options(a.frames[1], 128, 72);
  const at::Tensor t = raster::render_scene(a.frames[1], ro).contiguous();
  test::RgbImage ours{128, 72, std::vector<float>(128 * 72 * 3)};
  const float* p = t.data_ptr<float>();
  for (size_t i = 0; i < 128 * 72; ++i)
    for (int c = 0; c < 3; ++c) ours.rgb[3 * i + c] = p[4 * i + c] + (1 - p[4 * i + 3]);
  EXPECT_LE(test::mean_abs_diff(ours, theirs), 2.0 / 255);
}

TEST(lottie_json, background_is_a_solid_layer_at_the_bottom) {
  VectorAnimation a = two_squares(2);
  a.background = svg::Rgba{1, 0.5f, 0, 1};
  const json j = json::parse(lottie_json(a));
  const json& bg = j["layers"].back();
  EXPECT_EQ(bg["ty"], 1);
  EXPECT_EQ(bg["sc"], "#ff8000");
  EXPECT_EQ(bg["sw"], 64);
  EXPECT_EQ(bg["sh"], 48);
}

TEST(lottie_json, rlottie_draws_later_paths_and_strokes_on_top) {
  VectorAnimation a = two_squares(2);
  for (svg::Scene& s : a.frames) {
    s.paths[1].stroke.kind = svg::Paint::Kind::Solid;
    s.paths[1].stroke.color = {0, 1, 0, 1};
    s.paths[1].stroke_style.width = 6;
  }
  const test::RgbImage im = test::render_rlottie(lottie_json(a), 0, 64, 48);
  const auto px = [&](int x, int y) {
    const float* p = &im.rgb[3 * (static_cast<size_t>(y) * 64 + x)];
    return std::array<float, 3>{p[0], p[1], p[2]};
  };
  EXPECT_NEAR(px(30, 30)[2], 1, 0.02);  // overlap of red and blue: blue (painted later) on top
  EXPECT_NEAR(px(30, 30)[0], 0, 0.02);
  EXPECT_NEAR(px(12, 12)[0], 1, 0.02);  // red alone
  EXPECT_NEAR(px(40, 16)[1], 1, 0.02);  // blue's stroke over blue's fill and red
  EXPECT_NEAR(px(40, 16)[2], 0, 0.02);
}

TEST(lottie_json, opacity_groups_composite_as_one_in_rlottie) {
  VectorAnimation a = two_squares(2);
  for (svg::Scene& s : a.frames) {
    s.opacity_groups.push_back({"fade", 0.5f, -1});
    for (svg::Path& p : s.paths) p.opacity_group = 0;
  }
  const test::RgbImage im = test::render_rlottie(lottie_json(a), 0, 64, 48);
  const float* px = &im.rgb[3 * (30 * 64 + 30)];
  // Blue at half opacity over white; red under it does not show through (SVG group opacity).
  EXPECT_NEAR(px[0], 0.5, 0.02);
  EXPECT_NEAR(px[1], 0.5, 0.02);
  EXPECT_NEAR(px[2], 1.0, 0.02);
  EXPECT_LE(test::mean_abs_diff(test::render_ours(a.frames[0]), im), 1.0 / 255);
}

TEST(lottie_json, element_opacity_fades_fill_and_stroke_as_one_in_rlottie) {
  VectorAnimation a = two_squares(1);
  svg::Path& p = a.frames[0].paths[1];
  p.stroke.kind = svg::Paint::Kind::Solid;
  p.stroke.color = {0, 1, 0, 1};
  p.stroke_style.width = 8;
  p.opacity = 0.5f;
  const std::string text = lottie_json(a);
  const json j = json::parse(text);
  EXPECT_EQ(j["layers"][0]["ty"], 0);  // a precomposition of the stroke and the fill
  EXPECT_EQ(j["layers"][0]["ks"]["o"]["k"], 50);
  EXPECT_EQ(j["assets"][0]["layers"].size(), 2u);
  const test::RgbImage im = test::render_rlottie(text, 0, 64, 48);
  const float* px = &im.rgb[3 * (30 * 64 + 26)];  // inside the stroke, over blue's fill and red
  EXPECT_NEAR(px[0], 0.5, 0.02);  // green at half opacity over red: the fill does not show through
  EXPECT_NEAR(px[1], 0.5, 0.02);
  EXPECT_NEAR(px[2], 0.0, 0.02);
  EXPECT_LE(test::mean_abs_diff(test::render_ours(a.frames[0]), im), 1.0 / 255);
}

TEST(lottie_json, clip_and_luminance_masks_are_track_mattes_in_rlottie) {
  using Role = svg::OpacityGroup::Role;
  // Red clipped to a small square (alpha matte), blue under a grey luminance mask (luma matte).
  VectorAnimation a = two_squares(2);
  for (svg::Scene& s : a.frames) {
    s.opacity_groups = {{"host1", 1, -1, Role::Content}, {"clip", 1, 0, Role::MaskAlpha},
                        {"host2", 1, -1, Role::Content}, {"mask", 1, 2, Role::MaskLuminance}};
    svg::Path red = s.paths[0], blue = s.paths[1];
    red.opacity_group = 0;
    blue.opacity_group = 2;
    svg::Path clip = square("clip", 10, 10, 12, {0, 0, 0, 1});
    clip.opacity_group = 1;
    svg::Path grey = square("grey", 24, 16, 30, {0.5f, 0.5f, 0.5f, 1});
    grey.opacity_group = 3;
    s.paths = {red, clip, blue, grey};
  }
  const std::string text = lottie_json(a);
  const json j = json::parse(text);
  // Top first: the luma matte, the blue precomposition, the alpha matte, the red precomposition.
  ASSERT_EQ(j["layers"].size(), 4u);
  EXPECT_EQ(j["layers"][0]["td"], 1);
  EXPECT_EQ(j["layers"][1]["tt"], 3);
  EXPECT_EQ(j["layers"][2]["td"], 1);
  EXPECT_EQ(j["layers"][3]["tt"], 1);
  const test::RgbImage im = test::render_rlottie(text, 0, 64, 48);
  const float* clipped = &im.rgb[3 * (12 * 64 + 12)];  // red inside the clip square
  EXPECT_NEAR(clipped[0], 1.0, 0.02);
  EXPECT_NEAR(clipped[1], 0.0, 0.02);
  const float* outside = &im.rgb[3 * (30 * 64 + 12)];  // red's square outside the clip: white
  EXPECT_NEAR(outside[1], 1.0, 0.02);
  const float* half = &im.rgb[3 * (40 * 64 + 40)];  // blue at half (the mask's luminance) over white
  EXPECT_NEAR(half[0], 0.5, 0.03);
  EXPECT_NEAR(half[2], 1.0, 0.03);
  EXPECT_LE(test::mean_abs_diff(test::render_ours(a.frames[0]), im), 1.5 / 255);
}

// The acceptance check: rlottie's render of each frame of our Lottie matches our own render of
// the frame (the layered twemoji with half its paths in an opacity group). Threshold: mean absolute
// RGB difference over white ≤ 3/255 per frame (anti-aliasing; radial gradients under non-similar
// affines use a circle of the same area; measured ≤ 0.7/255).
TEST(lottie_json, rlottie_render_matches_our_frames) {
  constexpr int kFrames = 12, kSize = 128;
  for (const std::string& file : test::clipart_files()) {
    VectorAnimation a = test::sine_bend_animation(test::load_fitted(file, kSize), kFrames, 12);
    if (file == test::clipart_files().back()) test::add_opacity_group(a, 0.6f);  // overlapping layers, faded as one
    const std::string text = lottie_json(a);
    double worst = 0;
    for (int f = 0; f < kFrames; ++f) {
      const test::RgbImage ours = test::render_ours(a.frames[static_cast<size_t>(f)]);
      const test::RgbImage theirs = test::render_rlottie(text, f, ours.width, ours.height);
      const double d = test::mean_abs_diff(ours, theirs);
      worst = std::max(worst, d);
      EXPECT_LE(d, 3.0 / 255) << file << " frame " << f;
    }
    // The comparison can fail: frame 0 against rlottie's frame half a loop later.
    const double shifted = test::mean_abs_diff(test::render_ours(a.frames[kFrames / 4]),
                                               test::render_rlottie(text, 3 * kFrames / 4, kSize, kSize));
    std::printf("rlottie vs ours, %s: worst mean abs diff %.3f/255, mismatched frames %.3f/255\n", file.c_str(),
                worst * 255, shifted * 255);
    EXPECT_GT(shifted, 3.0 / 255) << file;
  }
}

// A 4 × 3 picture of distinct colours under a rotation, shear and non-uniform scale that change
// per frame: rlottie draws the image layer (under its placement layer) where our renderer draws
// the picture paint.
TEST(lottie_json, pictures_are_image_layers_that_rlottie_draws_where_we_do) {
  auto pic = std::make_shared<svg::Picture>();
  pic->width = 4, pic->height = 3;
  for (int k = 0; k < 12; ++k)
    pic->rgba.insert(pic->rgba.end(), {uint8_t(40 + 18 * k), uint8_t(255 - 20 * k), uint8_t(k % 2 ? 230 : 20), 255});
  VectorAnimation a;
  a.fps = 12;
  for (int f = 0; f < 3; ++f) {
    svg::Scene s;
    s.width = s.height = 96;
    const double t = 0.3 * f;
    const svg::Affine m = svg::Affine::translate(40 + 4 * f, 20) *
                          svg::Affine{std::cos(t), std::sin(t), -std::sin(t), std::cos(t), 0, 0} *
                          svg::Affine{1, 0, 0.25 * f, 1, 0, 0} * svg::Affine::scale(12, 14);
    svg::Path p = square("pic", 0, 0, 1, {0, 0, 0, 1});
    for (auto& v : p.contours[0].points) v = (m * svg::Affine::scale(4, 3)).apply(v);
    p.fill.kind = svg::Paint::Kind::Image;
    p.fill.image.picture = pic;
    p.fill.image.to_canvas = m;
    s.paths.push_back(p);
    a.frames.push_back(s);
  }
  const std::string text = lottie_json(a);
  const json j = json::parse(text);
  ASSERT_EQ(j["assets"].size(), 1u);
  EXPECT_EQ(j["assets"][0]["p"].get<std::string>().rfind("data:image/png;base64,", 0), 0u);
  // Top first: the placement (null) layer, then the image layer parented to it.
  EXPECT_EQ(j["layers"][0]["ty"], 3);
  EXPECT_EQ(j["layers"][1]["ty"], 2);
  EXPECT_EQ(j["layers"][1]["parent"], j["layers"][0]["ind"]);
  for (int f = 0; f < 3; ++f) {
    const test::RgbImage ours = test::render_ours(a.frames[static_cast<size_t>(f)]);
    const test::RgbImage theirs = test::render_rlottie(text, f, ours.width, ours.height);
    // Bilinear (ours) against rlottie's sampling: the edges of 12-px texels differ, the rest agrees.
    EXPECT_LE(test::mean_abs_diff(ours, theirs), 6.0 / 255) << "frame " << f;
  }
  // The check can fail: frame 0 against frame 2.
  EXPECT_GT(test::mean_abs_diff(test::render_ours(a.frames[0]), test::render_rlottie(text, 2, 96, 96)), 6.0 / 255);
}

std::string spec_package() {
  return std::string(ANICLIPART_SOURCE_DIR) + "/third_party/clipart/node_modules/@lottie-animation-community/lottie-specs";
}

// Validates every file named on the command line with the package's validator and schema (what
// its bin/validate.js does for one file), in one node process; prints the errors, exits 1 if any.
const char* kValidateScript = R"(
const path = require('path'), fs = require('fs');
const pkg = process.argv[2];
const {LottieValidator, get_schema_path} = require(path.join(pkg, 'src/validator-node.js'));
const ajv2020 = require(require.resolve('ajv/dist/2020', {paths: [pkg]}));
const validator = new LottieValidator(ajv2020.Ajv2020, JSON.parse(fs.readFileSync(get_schema_path(), 'utf8')));
let failed = 0;
for (const file of process.argv.slice(3)) {
  const errors = validator.validate(fs.readFileSync(file, 'utf8'), true).filter((e) => e.type == 'error');
  console.log(file + ': ' + (errors.length ? JSON.stringify(errors, null, 1) : 'ok'));
  if (errors.length) failed++;
}
process.exit(failed ? 1 : 0);
)";

// The acceptance check: the Lottie specification's own validator (its JSON schema, ajv 2020)
// accepts our files: three clipart, hold and linear keyframes, a background layer; only warnings
// remain, for the legacy fields lottie-web needs (v, ddd, sr, st, bm, ao, np). A damaged file is
// refused, so the check can fail.
TEST(lottie_json, passes_the_lottie_specification_validator) {
  if (test::run("node --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "node is not installed (scripts/setup.sh)";
  if (!std::filesystem::exists(spec_package() + "/src/validator-node.js"))
    GTEST_SKIP() << "npm @lottie-animation-community/lottie-specs is not installed (scripts/setup.sh)";
  const std::string dir = test::scratch("validator");
  core::write_file_atomic(dir + "/validate.js", kValidateScript);
  std::string files;
  int n = 0;
  for (const std::string& file : test::clipart_files())
    for (Interpolation mode : {Interpolation::Hold, Interpolation::Linear}) {
      VectorAnimation a = test::sine_bend_animation(test::load_fitted(file, 128), 6, 12);
      if (n == 0) {
        a.background = svg::Rgba{1, 1, 1, 1};
        test::add_opacity_group(a, 0.8f);  // a precomposition
      }
      LottieOptions o;
      o.interpolation = mode;
      const std::string out = dir + "/anim" + std::to_string(n++) + ".json";
      write_lottie(out, a, o);
      files += " " + out;
    }
  const std::string node = "node " + dir + "/validate.js " + spec_package();
  const int rc = test::run(node + files + " >" + dir + "/log.txt 2>&1");
  EXPECT_EQ(rc, 0) << core::read_file(dir + "/log.txt").substr(0, 4000);
  json broken = json::parse(core::read_file(dir + "/anim0.json"));
  broken["layers"][0]["ip"] = "zero";
  broken["layers"][0]["shapes"][0]["it"][0]["ty"] = 7;
  core::write_file_atomic(dir + "/broken.json", broken.dump());
  EXPECT_NE(test::run(node + " " + dir + "/broken.json >/dev/null 2>&1"), 0);
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

std::string zip_entry(zip_t* z, const std::string& name) {
  zip_stat_t st;
  if (zip_stat(z, name.c_str(), 0, &st) != 0) return "<missing>";
  zip_file_t* f = zip_fopen(z, name.c_str(), 0);
  std::string data(st.size, '\0');
  const zip_int64_t n = zip_fread(f, data.data(), st.size);
  zip_fclose(f);
  data.resize(n < 0 ? 0 : static_cast<size_t>(n));
  return data;
}

TEST(write_dotlottie, zip_holds_the_manifest_and_the_animation) {
  const VectorAnimation a = two_squares(3);
  const std::string dir = test::scratch("dotlottie");
  const std::string path = dir + "/out.lottie";
  write_dotlottie(path, a, {}, "dance");
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_RDONLY, &err);
  ASSERT_NE(z, nullptr);
  EXPECT_EQ(zip_get_num_entries(z, 0), 2);
  const json manifest = json::parse(zip_entry(z, "manifest.json"));
  EXPECT_EQ(manifest["animations"][0]["id"], "dance");
  EXPECT_EQ(manifest["activeAnimationId"], "dance");
  EXPECT_EQ(zip_entry(z, "animations/dance.json"), lottie_json(a));
  zip_close(z);
  EXPECT_THROW(write_dotlottie(dir + "/x.lottie", a, {}, "../evil"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.lottie"));
  try {
    write_dotlottie("/nonexistent-dir/x.lottie", a);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.lottie"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aniclipart::vector_anim
