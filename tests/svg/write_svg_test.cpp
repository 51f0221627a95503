#include "aniclipart/svg/write_svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/scene_compare.h"
#include "corpus_common.h"
#include "test_paths.h"
#include "test_util.h"

using namespace aniclipart;
using namespace aniclipart::svg;

namespace {

void expect_round_trip(const Scene& s, const std::string& what) {
  const std::string text = write_svg(s);
  Scene back;
  try {
    back = read_svg_string(text, what);
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": the written SVG does not read back: " << e.what();
    return;
  }
  Scene expected = s;
  expected.warnings.clear();  // warnings are not part of the document
  std::string diff;
  EXPECT_TRUE(scenes_equal(back, expected, &diff)) << what << ": " << diff;
}

Scene hand_written() {
  Scene s;
  s.width = 123.5;
  s.height = 77.25;
  Path a;
  a.id = "a&<\"b";
  a.element = "circle";
  a.groups = {"outer", "", "inner"};
  Contour c;
  c.points = {{0.1, 1.0 / 3.0}, {1e-7, -2.5}, {M_PI, 1e5}, {-0.0, 3}};
  c.closed = true;
  a.contours = {c, Contour{{{5, 5}}, true}};
  a.fill.kind = Paint::Kind::Solid;
  a.fill.color = Rgba{0.3f, 0.6f, 1.0f / 3.0f, 0.7f};
  a.fill.opacity = 0.4f;
  a.fill_rule = FillRule::EvenOdd;
  a.stroke.kind = Paint::Kind::Gradient;
  Gradient& g = a.stroke.gradient;
  g.type = Gradient::Type::Radial;
  g.id = "grad";
  g.center = {1.5, 2.5};
  g.focal = {1.25, 2};
  g.radius = 7.125;
  g.focal_radius = 0.5;
  g.to_canvas = Affine{1.1, 0.2, -0.3, 0.9, 12.75, -4};
  g.spread = Spread::Repeat;
  g.stops = {{0, Rgba{1, 0, 0, 1}}, {0.25, Rgba{0.1f, 0.2f, 0.3f, 0.4f}}, {1, Rgba{0, 0, 1, 0}}};
  a.stroke.opacity = 0.9f;
  a.stroke_style.width = 2.75;
  a.stroke_style.cap = LineCap::Square;
  a.stroke_style.join = LineJoin::Bevel;
  a.stroke_style.miter_limit = 10.5;
  a.stroke_style.dashes = {1, 2.5, 3, 0.5};
  a.stroke_style.dash_offset = 1.25;
  a.opacity = 0.6f;
  a.opacity_group = 1;
  s.paths.push_back(a);

  Path b;
  b.element = "path";
  b.groups = {"outer"};
  b.contours = {Contour{{{1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}}, false}};
  b.fill.kind = Paint::Kind::Gradient;
  b.fill.gradient.type = Gradient::Type::Linear;
  b.fill.gradient.id = "grad";  // same id as above, different gradient
  b.fill.gradient.p0 = {0, 0};
  b.fill.gradient.p1 = {10, 5};
  b.fill.gradient.stops = {{0.5, Rgba{0, 1, 0, 1}}};
  b.opacity_group = 0;
  s.paths.push_back(b);

  Path c2 = b;
  c2.groups = {};
  c2.opacity_group = -1;
  c2.fill.kind = Paint::Kind::None;
  c2.fill.gradient = Gradient{};
  c2.fill.opacity = 0.5f;
  s.paths.push_back(c2);

  s.opacity_groups = {OpacityGroup{"outer", 0.5f, -1}, OpacityGroup{"inner", 0.75f, 0}};
  return s;
}

}  // namespace

TEST(write_svg, hand_written_scene_round_trips_exactly) { expect_round_trip(hand_written(), "hand-written"); }

TEST(write_svg, numbers_use_shortest_round_trip_form) {
  const std::string t = write_svg(hand_written());
  EXPECT_NE(t.find("0.3333333333333333"), std::string::npos);
  EXPECT_NE(t.find("3.141592653589793"), std::string::npos);
  EXPECT_NE(t.find("width=\"123.5\""), std::string::npos);
  EXPECT_NE(t.find("aniclipart:element=\"circle\""), std::string::npos);
  EXPECT_NE(t.find("id=\"a&amp;&lt;&quot;b\""), std::string::npos);
}

TEST(write_svg, empty_scene) {
  Scene s;
  s.width = 10;
  s.height = 20;
  const std::string t = write_svg(s);
  EXPECT_NE(t.find("viewBox=\"0 0 10 20\""), std::string::npos);
  // An empty drawing with a size reads back.
  expect_round_trip(s, "empty");
}

TEST(write_svg, test_data_and_normalized_scenes_round_trip) {
  const Scene s = read_svg_file(aniclipart::test::data_path("svg/shapes.svg"));
  expect_round_trip(s, "shapes.svg");
  expect_round_trip(normalize(s), "shapes.svg normalized");
}

TEST(write_svg, fifty_openclipart_files_round_trip) {
  const auto all = svg::test::svg_files_under(aniclipart::test::openclipart_path(""));
  if (all.empty()) GTEST_SKIP() << "openclipart-svg is not installed";
  const auto files = svg::test::every_nth(all, all.size() / 50);
  size_t n = 0;
  for (const std::string& f : files) {
    Scene s;
    try {
      s = read_svg_file(f);
    } catch (const Error&) {
      continue;
    }
    ++n;
    expect_round_trip(s, f);
  }
  EXPECT_GE(n, 45u);
}

TEST(write_svg, clip_paths_masks_and_viewport_clips_round_trip) {
  // Every resvg suite case of clipPath, mask and nested viewports that reads without warnings.
  namespace fs = std::filesystem;
  int checked = 0;
  for (const char* dir : {"masking/clipPath", "masking/mask", "structure/svg", "structure/symbol"}) {
    const fs::path root = aniclipart::test::data_path(std::string("resvg/tests/") + dir);
    for (const auto& e : fs::directory_iterator(root)) {
      if (e.path().extension() != ".svg") continue;
      Scene s;
      try {
        s = read_svg_file(e.path().string());
      } catch (const Error&) {
        continue;  // refused by design (zero size, …)
      }
      if (!s.warnings.empty()) continue;
      bool masked = false;
      for (const auto& g : s.opacity_groups) masked |= g.role != OpacityGroup::Role::Content;
      if (!masked) continue;
      expect_round_trip(s, e.path().string());
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(write_svg, pictures_are_written_as_png_patterns_that_read_back_to_the_same_picture) {
  auto pic = std::make_shared<Picture>();
  pic->width = 3, pic->height = 2;
  for (int k = 0; k < 6; ++k) pic->rgba.insert(pic->rgba.end(), {uint8_t(40 * k), 200, uint8_t(255 - 40 * k), 255});
  Scene s;
  s.width = s.height = 50;
  Path p;
  p.id = "photo";
  p.element = "image";
  Contour c;
  const Affine m{8, 1, -2, 9, 12, 7};
  const Vec2 corners[5] = {{0, 0}, {3, 0}, {3, 2}, {0, 2}, {0, 0}};
  c.points.push_back(m.apply(corners[0]));
  for (int i = 1; i < 5; ++i) {
    const Vec2 a = m.apply(corners[i - 1]), b = m.apply(corners[i]);
    c.points.push_back(a + (1.0 / 3) * (b - a));
    c.points.push_back(a + (2.0 / 3) * (b - a));
    c.points.push_back(b);
  }
  c.closed = true;
  p.contours = {c};
  p.fill.kind = Paint::Kind::Image;
  p.fill.image = ImagePaint{"photo", pic, m, true};
  s.paths = {p};
  const std::string text = write_svg(s);
  EXPECT_NE(text.find("<pattern id=\"aniclipart-image-0\""), std::string::npos) << text;
  EXPECT_NE(text.find("href=\"data:image/png;base64,"), std::string::npos);
  const Scene back = read_svg_string(text, "written.svg");
  const Path* found = nullptr;
  for (const Path& q : back.paths)
    if (q.fill.kind == Paint::Kind::Image) found = &q;
  ASSERT_NE(found, nullptr);
  ASSERT_TRUE(found->fill.image.picture);
  EXPECT_EQ(found->fill.image.picture->rgba, pic->rgba);
  const Affine& r = found->fill.image.to_canvas;
  for (double v : {r.a - m.a, r.b - m.b, r.c - m.c, r.d - m.d, r.e - m.e, r.f - m.f}) EXPECT_NEAR(v, 0, 1e-9);
}

TEST(write_svg, filters_are_written_in_user_space_and_read_back_to_the_same_filter) {
  const Scene s = read_svg_string(
      "<svg xmlns='http://www.w3.org/2000/svg' width='200' height='100' viewBox='0 0 100 50'>"
      "<filter id='f' x='-0.2' y='-0.3' width='1.5' height='1.6' color-interpolation-filters='sRGB'>"
      "<feGaussianBlur in='SourceAlpha' stdDeviation='2 1'/><feOffset dx='3' dy='-2' result='o'/>"
      "<feFlood flood-color='#336699' flood-opacity='0.25' x='5' width='20'/>"
      "<feComposite in2='o' operator='in'/><feColorMatrix type='saturate' values='0.4'/>"
      "<feBlend in2='SourceGraphic' mode='screen'/>"
      "<feMerge><feMergeNode in='o'/><feMergeNode/></feMerge></filter>"
      "<g id='art' opacity='0.7' filter='url(#f)'><rect x='10' y='10' width='30' height='20' fill='red'/></g></svg>",
      "f.svg");
  ASSERT_EQ(s.filters.size(), 1u);
  const std::string text = write_svg(s);
  EXPECT_NE(text.find("filter=\"url(#aniclipart-filter-"), std::string::npos) << text;
  const Scene back = read_svg_string(text, "written.svg");
  ASSERT_EQ(back.filters.size(), 1u);
  const Filter &a = s.filters[0], &b = back.filters[0];
  EXPECT_NEAR(a.grow_left, b.grow_left, 1e-9);
  EXPECT_NEAR(a.grow_top, b.grow_top, 1e-9);
  EXPECT_NEAR(a.grow_right, b.grow_right, 1e-9);
  EXPECT_NEAR(a.grow_bottom, b.grow_bottom, 1e-9);
  ASSERT_EQ(a.primitives.size(), b.primitives.size());
  for (size_t k = 0; k < a.primitives.size(); ++k) {
    const FilterPrimitive &p = a.primitives[k], &q = b.primitives[k];
    EXPECT_EQ(p.type, q.type) << k;
    EXPECT_EQ(p.inputs, q.inputs) << k;
    EXPECT_EQ(p.linear_rgb, q.linear_rgb) << k;
    EXPECT_EQ(p.has_subregion, q.has_subregion) << k;
    EXPECT_NEAR(p.sub_x0, q.sub_x0, 1e-9) << k;
    EXPECT_NEAR(p.sub_x1, q.sub_x1, 1e-9) << k;
    EXPECT_NEAR(p.std_dev_x, q.std_dev_x, 1e-12) << k;
    EXPECT_NEAR(p.std_dev_y, q.std_dev_y, 1e-12) << k;
    EXPECT_NEAR(p.offset.x, q.offset.x, 1e-12) << k;
    EXPECT_NEAR(p.offset.y, q.offset.y, 1e-12) << k;
    EXPECT_FLOAT_EQ(p.flood.a, q.flood.a) << k;
    EXPECT_EQ(p.composite, q.composite) << k;
    EXPECT_EQ(p.blend, q.blend) << k;
    ASSERT_EQ(p.matrix.size(), q.matrix.size()) << k;
    for (size_t i = 0; i < p.matrix.size(); ++i) EXPECT_NEAR(p.matrix[i], q.matrix[i], 1e-12) << k;
  }
  // The group's opacity stays on the filtered group.
  const int g = back.paths[0].opacity_group;
  ASSERT_GE(g, 0);
  EXPECT_FLOAT_EQ(back.opacity_groups[static_cast<size_t>(g)].opacity, 0.7f);
  EXPECT_EQ(back.opacity_groups[static_cast<size_t>(g)].filter, 0);
}
