// Filters (raster/filters.h, raster/rasterize_filtered.h) and picture paints: the blur's mass and
// spread, flood/offset/merge values, the plain renderer against the differentiable one, and the
// gradient through a blurred, offset layer against finite differences.
#include "aniclipart/raster/filters.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/rasterize_filtered.h"
#include "aniclipart/raster/render.h"
#include "scene_builders.h"

using namespace aniclipart;
using test::filled;
using test::polygon_contour;
using test::scene_of;
using test::solid;

namespace {

raster::RgbaImage impulse(int n) {
  raster::RgbaImage img{n, n, std::vector<float>(static_cast<size_t>(n) * n * 4, 0.f)};
  for (int c = 0; c < 4; ++c) img.pixels[(static_cast<size_t>(n / 2) * n + n / 2) * 4 + c] = 1;
  return img;
}

// Σ alpha and the variance of the alpha along x around the centre.
void moments(const raster::RgbaImage& img, double& mass, double& var_x) {
  mass = var_x = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double a = img.pixels[(static_cast<size_t>(y) * img.width + x) * 4 + 3];
      mass += a;
      var_x += a * (x - img.width / 2) * (x - img.width / 2);
    }
  var_x /= mass;
}

// A square with a blurred, offset drop shadow under it (SourceAlpha → blur → offset, merged under
// SourceGraphic), in a group of opacity 0.8, as Inkscape writes drop shadows.
svg::Scene shadow_scene(double sigma) {
  svg::Scene s = scene_of(40, 40, {filled(polygon_contour({{12.3, 10.6}, {25.2, 11.4}, {24.1, 24.7}, {11.8, 23.3}}),
                                          solid(0.9f, 0.3f, 0.1f))});
  svg::Filter f;
  f.id = "shadow";
  f.grow_left = f.grow_top = f.grow_right = f.grow_bottom = 9;
  svg::FilterPrimitive blur;
  blur.type = svg::FilterPrimitive::Type::GaussianBlur;
  blur.inputs = {svg::FilterPrimitive::kSourceAlpha};
  blur.std_dev_x = blur.std_dev_y = sigma;
  svg::FilterPrimitive offset;
  offset.type = svg::FilterPrimitive::Type::Offset;
  offset.inputs = {0};
  offset.offset = {2, 3};
  svg::FilterPrimitive merge;
  merge.type = svg::FilterPrimitive::Type::Merge;
  merge.inputs = {1, svg::FilterPrimitive::kSourceGraphic};
  f.primitives = {blur, offset, merge};
  s.filters = {f};
  s.opacity_groups = {{"g", 0.8f, -1, svg::OpacityGroup::Role::Content, -1, 0}};
  s.paths[0].opacity_group = 0;
  return s;
}

// The colour primitives: a saturate matrix, an arithmetic composite with a blurred alpha, a
// soft-light blend over the source and a hue blend, in linearRGB and sRGB.
svg::Scene colour_scene(bool linear) {
  svg::Scene s = shadow_scene(1.2);
  svg::Filter& f = s.filters[0];
  using P = svg::FilterPrimitive;
  P matrix;
  matrix.type = P::Type::ColorMatrix;
  matrix.inputs = {P::kSourceGraphic};
  matrix.matrix = {0.5, 0.4, 0.1, 0, 0.05, 0.2, 0.7, 0.1, 0, 0, 0.1, 0.3, 0.6, 0, 0.1, 0, 0, 0, 0.9, 0};
  P arith;
  arith.type = P::Type::Composite;
  arith.composite = P::Operator::Arithmetic;
  arith.k1 = 0.4, arith.k2 = 0.5, arith.k3 = 0.3, arith.k4 = 0.02;
  arith.inputs = {3, 0};  // the matrix result with the blurred alpha
  P soft;
  soft.type = P::Type::Blend;
  soft.blend = P::BlendMode::SoftLight;
  soft.inputs = {4, P::kSourceGraphic};
  P hue;
  hue.type = P::Type::Blend;
  hue.blend = P::BlendMode::Hue;
  hue.inputs = {5, 1};
  f.primitives = {f.primitives[0], f.primitives[1], f.primitives[2], matrix, arith, soft, hue};
  for (P& p : f.primitives) p.linear_rgb = linear;
  return s;
}

double gradient_error(const svg::Scene& s, double* magnitude) {
  const auto o = raster::fit_options(s, 40, 40);
  const raster::FilteredLayout L = raster::make_filtered_layout(s, o);
  const at::Tensor rest = raster::scene_points(s, o.view, at::kDouble).unsqueeze(0);
  at::Generator gen = at::detail::createCPUGenerator(7);
  const at::Tensor w = at::rand({1, 40, 40, 4}, gen, at::kDouble);
  at::Tensor x = rest.clone().requires_grad_(true);
  (raster::rasterize_filtered(L, x) * w).sum().backward();
  const at::Tensor g = x.grad();
  double worst = 0;
  *magnitude = g.abs().sum().item<double>();
  for (int64_t k : {0, 3, 6, 9}) {
    for (int c = 0; c < 2; ++c) {
      const double eps = 1e-4;
      at::Tensor plus = rest.clone(), minus = rest.clone();
      plus[0][k][c] += eps;
      minus[0][k][c] -= eps;
      const double fd =
          ((raster::rasterize_filtered(L, plus) * w).sum() - (raster::rasterize_filtered(L, minus) * w).sum())
              .item<double>() / (2 * eps);
      worst = std::max(worst, std::abs(g[0][k][c].item<double>() - fd) / std::max(1.0, std::abs(fd)));
    }
  }
  return worst;
}

}  // namespace

TEST(gaussian_blur, keeps_the_mass_and_spreads_by_the_standard_deviation) {
  for (double sigma : {0.8, 1.5, 3.0, 6.0}) {
    raster::RgbaImage img = impulse(81);
    raster::gaussian_blur(img, sigma, sigma);
    double mass, var;
    moments(img, mass, var);
    EXPECT_NEAR(mass, 1, 1e-5) << sigma;
    // The sampled Gaussian (σ < 2) and the three boxes of width d (variance 3·(d² − 1)/12) both
    // approximate σ².
    EXPECT_NEAR(std::sqrt(var), sigma, 0.12 * sigma + 0.1) << sigma;
  }
  raster::RgbaImage img = impulse(21);
  raster::gaussian_blur(img, 0, 2.5);  // vertical only: the row of the impulse keeps one pixel
  EXPECT_FLOAT_EQ(img.pixels[(10 * 21 + 9) * 4 + 3], 0.f);
  EXPECT_GT(img.pixels[(9 * 21 + 10) * 4 + 3], 0.f);
}

TEST(render_scene, draws_floods_offsets_and_merges_in_the_filter_region) {
  svg::Scene s = shadow_scene(1.5);
  const at::Tensor img = raster::render_scene(s, raster::fit_options(s, 40, 40));
  // Inside the square: the source over the shadow, faded by the group.
  EXPECT_NEAR(img[17][18][3].item<float>(), 0.8f, 2e-3);
  EXPECT_NEAR(img[17][18][0].item<float>() / 0.8f, 0.9f, 4e-3);
  // Below-right of the square (offset 2, 3), black shadow; nothing above-left of it.
  EXPECT_GT(img[26][22][3].item<float>(), 0.3f);
  EXPECT_LT(img[26][22][0].item<float>(), 0.02f);
  EXPECT_LT(img[8][9][3].item<float>(), 0.01f);
  // Outside the region (content box grown by 9 px): transparent, even where a flood would reach.
  s.filters[0].primitives = {s.filters[0].primitives[0]};
  s.filters[0].primitives[0].type = svg::FilterPrimitive::Type::Flood;
  s.filters[0].primitives[0].flood = svg::Rgba{0, 1, 0, 0.5f};
  s.filters[0].primitives[0].linear_rgb = false;
  const at::Tensor flood = raster::render_scene(s, raster::fit_options(s, 40, 40));
  EXPECT_NEAR(flood[5][5][1].item<float>(), 0.4f, 3e-3);  // 0.5 · 0.8, inside the region
  EXPECT_NEAR(flood[36][36][3].item<float>(), 0.f, 1e-6);  // outside (region ends at 24.7 + 9)
}

TEST(rasterize_filtered, forward_matches_the_plain_renderer) {
  for (double sigma : {1.2, 2.6}) {
    const svg::Scene s = shadow_scene(sigma);
    const auto o = raster::fit_options(s, 40, 40);
    const at::Tensor plain = raster::render_scene(s, o);
    const raster::FilteredLayout L = raster::make_filtered_layout(s, o);
    ASSERT_EQ(L.stages.size(), 1u);
    const at::Tensor pts = raster::scene_points(s, o.view, at::kFloat).unsqueeze(0);
    const at::Tensor diff = (raster::rasterize_filtered(L, pts)[0] - plain).abs();
    // The plain renderer's result goes through an 8-bit picture: within one level.
    EXPECT_LT(diff.max().item<float>(), 1.5f / 255) << sigma;
  }
}

TEST(rasterize_filtered, colour_primitives_match_the_plain_renderer_and_finite_differences) {
  for (bool linear : {true, false}) {
    const svg::Scene s = colour_scene(linear);
    const auto o = raster::fit_options(s, 40, 40);
    const at::Tensor plain = raster::render_scene(s, o);
    const at::Tensor pts = raster::scene_points(s, o.view, at::kFloat).unsqueeze(0);
    const at::Tensor ours = raster::rasterize_filtered(raster::make_filtered_layout(s, o), pts)[0];
    EXPECT_LT((ours - plain).abs().max().item<float>(), 2.0f / 255) << linear;
    EXPECT_GT(plain.select(2, 3).sum().item<float>(), 50.f);  // something is drawn
    double magnitude = 0;
    EXPECT_LT(gradient_error(s, &magnitude), 2e-3) << linear;
    EXPECT_GT(magnitude, 1.0);  // the points do move the image
  }
}

TEST(rasterize_filtered, gradient_through_blur_offset_and_merge_matches_finite_differences) {
  for (double sigma : {1.2, 2.6}) {  // the sampled Gaussian, then the box blurs
    double magnitude = 0;
    EXPECT_LT(gradient_error(shadow_scene(sigma), &magnitude), 1e-3) << "sigma " << sigma;
    EXPECT_GT(magnitude, 1.0);  // the points do move the image
  }
}

TEST(render_scene, a_picture_paint_samples_texel_centres_exactly_and_bilinearly_between) {
  auto pic = std::make_shared<svg::Picture>();
  pic->width = 2, pic->height = 1;
  pic->rgba = {255, 0, 0, 255, 0, 0, 255, 255};  // red, blue
  svg::Path p = filled(polygon_contour({{0, 0}, {8, 0}, {8, 4}, {0, 4}}), solid(0, 0, 0));
  p.fill.kind = svg::Paint::Kind::Image;
  p.fill.image.picture = pic;
  p.fill.image.to_canvas = svg::Affine::scale(4, 4);  // each texel 4 × 4 px
  svg::Scene s = scene_of(8, 4, {p});
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 8, 4));
  // Pixel centre x = 0.5 → texel 0.125: clamped to the red texel; x = 3.5 → 0.875: 3/4 red… the
  // red and blue centres are at 2 and 6 px.
  EXPECT_NEAR(img[1][0][0].item<float>(), 1, 1e-6);
  EXPECT_NEAR(img[1][3][0].item<float>(), 0.625f, 1e-5);  // (3.5 − 2) / 4 = 0.375 of the way to blue
  EXPECT_NEAR(img[1][3][2].item<float>(), 0.375f, 1e-5);
  EXPECT_NEAR(img[1][7][2].item<float>(), 1, 1e-6);
  p.fill.image.smooth = false;
  s = scene_of(8, 4, {p});
  img = raster::render_scene(s, raster::fit_options(s, 8, 4));
  EXPECT_NEAR(img[1][3][0].item<float>(), 1, 1e-6);  // nearest texel
  // Minified 8 times: box-reduced, the average colour.
  s.width = 1, s.height = 1;
  p.fill.image.smooth = true;
  p.fill.image.to_canvas = svg::Affine::scale(1.0 / 16, 1.0 / 16);
  p.contours = {polygon_contour({{0, 0}, {0.125, 0}, {0.125, 0.0625}, {0, 0.0625}})};
  s.paths = {p};
  raster::RenderOptions o;
  o.width = o.height = 1;
  o.view = svg::Affine::scale(8, 16);
  img = raster::render_scene(s, o);
  EXPECT_NEAR(img[0][0][0].item<float>(), img[0][0][2].item<float>(), 1e-5);
}
