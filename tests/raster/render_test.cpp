#include "aniclipart/raster/render.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "scene_builders.h"

using namespace aniclipart;
using test::filled;
using test::polygon_contour;
using test::scene_of;
using test::solid;

namespace {
float px(const at::Tensor& img, int x, int y, int c) { return img[y][x][c].item<float>(); }
}  // namespace

TEST(render_scene, square_on_pixel_grid_is_exact) {
  auto s = scene_of(8, 8, {filled(polygon_contour({{2, 2}, {6, 2}, {6, 6}, {2, 6}}), solid(1, 0, 0))});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 8, 8));
  ASSERT_EQ(img.sizes(), (at::IntArrayRef{8, 8, 4}));
  EXPECT_FLOAT_EQ(px(img, 3, 3, 0), 1);
  EXPECT_FLOAT_EQ(px(img, 3, 3, 3), 1);
  EXPECT_FLOAT_EQ(px(img, 1, 3, 3), 0);
  EXPECT_NEAR(img.select(2, 3).sum().item<double>(), 16, 1e-5);
}

TEST(render_scene, circle_area_matches) {
  auto s = scene_of(64, 64, {filled(test::circle_contour(32.3, 31.7, 20), solid(0, 0, 1))});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 64, 64));
  // The 4-cubic circle lies outside the disc by at most 2.7e-4·r; the flattening's chords (error
  // ε = 0.02 px) cut off at most ⅔·ε·perimeter.
  const double sum = img.select(2, 3).sum().item<double>();
  EXPECT_LT(sum, M_PI * 400 * (1 + 5.5e-4));
  EXPECT_GT(sum, M_PI * 400 - 2.0 / 3 * 0.02 * 2 * M_PI * 20);
}

TEST(render_scene, source_over_compositing_of_translucent_paths) {
  auto s = scene_of(4, 4,
                    {filled(polygon_contour({{0, 0}, {4, 0}, {4, 4}, {0, 4}}), solid(1, 0, 0, 1, 0.5f)),
                     filled(polygon_contour({{0, 0}, {4, 0}, {4, 4}, {0, 4}}), solid(0, 0, 1, 0.5f))});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 4, 4));
  // top: (0,0,0.5,0.5) over (0.5,0,0,0.5)
  EXPECT_NEAR(px(img, 1, 1, 0), 0.25, 1e-6);
  EXPECT_NEAR(px(img, 1, 1, 2), 0.5, 1e-6);
  EXPECT_NEAR(px(img, 1, 1, 3), 0.75, 1e-6);
}

TEST(render_scene, background_is_painted_under_the_scene) {
  auto s = scene_of(4, 4, {filled(polygon_contour({{0, 0}, {2, 0}, {2, 4}, {0, 4}}), solid(0, 0, 0))});
  auto o = raster::fit_options(s, 4, 4);
  o.background = {1, 1, 1, 1};
  at::Tensor img = raster::render_scene(s, o);
  EXPECT_FLOAT_EQ(px(img, 3, 0, 0), 1);
  EXPECT_FLOAT_EQ(px(img, 3, 0, 3), 1);
  EXPECT_FLOAT_EQ(px(img, 0, 0, 0), 0);
}

TEST(render_scene, opacity_group_fades_overlapping_children_together) {
  auto sq = polygon_contour({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  auto s = scene_of(4, 4, {filled(sq, solid(1, 0, 0)), filled(sq, solid(0, 1, 0))});
  s.opacity_groups.push_back({"g", 0.5f, -1});
  s.paths[0].opacity_group = s.paths[1].opacity_group = 0;
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 4, 4));
  // The group is opaque green, then faded: no red shows through.
  EXPECT_NEAR(px(img, 2, 2, 0), 0, 1e-6);
  EXPECT_NEAR(px(img, 2, 2, 1), 0.5, 1e-6);
  EXPECT_NEAR(px(img, 2, 2, 3), 0.5, 1e-6);
}

TEST(render_scene, element_opacity_fades_fill_and_stroke_together) {
  auto p = filled(polygon_contour({{2, 2}, {14, 2}, {14, 14}, {2, 14}}), solid(1, 0, 0));
  p.stroke = solid(0, 0, 1);
  p.stroke_style.width = 4;
  p.opacity = 0.5f;
  auto s = scene_of(16, 16, {p});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 16, 16));
  // On the inner half of the stroke, the stroke hides the fill before fading.
  EXPECT_NEAR(px(img, 8, 2, 0), 0, 1e-6);
  EXPECT_NEAR(px(img, 8, 2, 2), 0.5, 1e-6);
  EXPECT_NEAR(px(img, 8, 8, 0), 0.5, 1e-6);
}

TEST(render_scene, evenodd_cuts_holes_nonzero_does_not) {
  svg::Path p = filled(polygon_contour({{0, 0}, {8, 0}, {8, 8}, {0, 8}}), solid(0, 0, 0));
  p.contours.push_back(polygon_contour({{2, 2}, {6, 2}, {6, 6}, {2, 6}}));
  auto s = scene_of(8, 8, {p});
  at::Tensor nz = raster::render_scene(s, raster::fit_options(s, 8, 8));
  s.paths[0].fill_rule = svg::FillRule::EvenOdd;
  at::Tensor eo = raster::render_scene(s, raster::fit_options(s, 8, 8));
  EXPECT_FLOAT_EQ(px(nz, 4, 4, 3), 1);
  EXPECT_FLOAT_EQ(px(eo, 4, 4, 3), 0);
  EXPECT_FLOAT_EQ(px(eo, 1, 1, 3), 1);
}

TEST(render_scene, scaled_view_and_geometry_outside_the_canvas) {
  auto s = scene_of(4, 4, {filled(polygon_contour({{-100, -100}, {2, -100}, {2, 100}, {-100, 100}}), solid(1, 1, 1))});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 8, 8));
  EXPECT_FLOAT_EQ(px(img, 0, 0, 3), 1);
  EXPECT_FLOAT_EQ(px(img, 3, 7, 3), 1);
  EXPECT_FLOAT_EQ(px(img, 4, 7, 3), 0);
}

TEST(render_scene, non_finite_points_are_skipped_not_fatal) {
  auto c = polygon_contour({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  c.points[4].x = std::numeric_limits<double>::quiet_NaN();
  auto s = scene_of(4, 4, {filled(c, solid(1, 1, 1))});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 4, 4));
  EXPECT_TRUE(at::isfinite(img).all().item<bool>());
}

TEST(render_scene, rejects_bad_sizes) {
  auto s = scene_of(4, 4, {});
  EXPECT_THROW(raster::render_scene(s, raster::fit_options(s, 0, 4)), Error);
  EXPECT_THROW(raster::render_scene(s, raster::fit_options(s, 4, 100000)), Error);
}

TEST(to_straight_rgba8, unpremultiplies_and_rounds) {
  at::Tensor img = at::zeros({1, 2, 4});
  img[0][0][0] = 0.25f;
  img[0][0][3] = 0.5f;
  img[0][1][1] = 1.0f;
  img[0][1][3] = 1.0f;
  at::Tensor b = raster::to_straight_rgba8(img);
  EXPECT_EQ(b[0][0][0].item<uint8_t>(), 128);
  EXPECT_EQ(b[0][0][3].item<uint8_t>(), 128);
  EXPECT_EQ(b[0][1][1].item<uint8_t>(), 255);
}

TEST(render_scene, hairline_strokes_get_their_exact_area) {
  // A 0.05 px wide horizontal stroke covers 5% of each pixel it crosses. (librsvg's sampled
  // scan converter misses such hairlines between its sample rows and draws almost nothing; the
  // exact-area rasterizer keeps them, as the many-hairline "shading" of some clipart needs.)
  svg::Path p;
  p.contours.push_back(test::open_contour({{1, 2.5}, {7, 2.5}}));
  p.stroke = solid(0, 0, 0);
  p.stroke_style.width = 0.05;
  auto s = scene_of(8, 4, {p});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 8, 4));
  EXPECT_NEAR(px(img, 3, 2, 3), 0.05, 1e-6);
  EXPECT_NEAR(px(img, 3, 1, 3), 0.0, 1e-9);
}
