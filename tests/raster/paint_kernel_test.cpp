#include "paint_kernel.h"

#include "aniclipart/svg/scene.h"

#include <gtest/gtest.h>

using namespace aniclipart;
using namespace aniclipart::raster;

namespace {
svg::Paint gradient(svg::Gradient::Type type, svg::Spread spread) {
  svg::Paint p;
  p.kind = svg::Paint::Kind::Gradient;
  p.gradient.type = type;
  p.gradient.spread = spread;
  p.gradient.p0 = {0, 0};
  p.gradient.p1 = {10, 0};
  p.gradient.center = {0, 0};
  p.gradient.focal = {0, 0};
  p.gradient.radius = 10;
  p.gradient.stops = {{0, {1, 0, 0, 1}}, {1, {0, 0, 1, 1}}};
  return p;
}
}  // namespace

TEST(PaintSampler, solid_is_premultiplied_with_opacity) {
  svg::Paint p;
  p.kind = svg::Paint::Kind::Solid;
  p.color = {1, 0.5f, 0, 0.5f};
  p.opacity = 0.5f;
  float c[4];
  make_paint_sampler(p, {}).sample(3, 3, c);
  EXPECT_FLOAT_EQ(c[3], 0.25f);
  EXPECT_FLOAT_EQ(c[0], 0.25f);
  EXPECT_FLOAT_EQ(c[1], 0.125f);
}

TEST(PaintSampler, linear_gradient_pad_reflect_repeat) {
  float c[4];
  auto pad = make_paint_sampler(gradient(svg::Gradient::Type::Linear, svg::Spread::Pad), {});
  pad.sample(2.5, 7, c);
  EXPECT_NEAR(c[0], 0.75, 1e-6);
  EXPECT_NEAR(c[2], 0.25, 1e-6);
  pad.sample(-4, 0, c);
  EXPECT_NEAR(c[0], 1, 1e-6);
  pad.sample(30, 0, c);
  EXPECT_NEAR(c[2], 1, 1e-6);
  auto rep = make_paint_sampler(gradient(svg::Gradient::Type::Linear, svg::Spread::Repeat), {});
  rep.sample(12.5, 0, c);
  EXPECT_NEAR(c[0], 0.75, 1e-6);
  auto ref = make_paint_sampler(gradient(svg::Gradient::Type::Linear, svg::Spread::Reflect), {});
  ref.sample(12.5, 0, c);
  EXPECT_NEAR(c[0], 0.25, 1e-6);
}

TEST(PaintSampler, gradient_follows_the_view_transform) {
  float c[4];
  // Output pixels are twice the canvas: x = 5 in output is x = 2.5 in gradient space.
  auto s = make_paint_sampler(gradient(svg::Gradient::Type::Linear, svg::Spread::Pad), svg::Affine::scale(2, 2));
  s.sample(5, 0, c);
  EXPECT_NEAR(c[0], 0.75, 1e-6);
}

TEST(PaintSampler, radial_gradient_with_and_without_focus) {
  float c[4];
  auto s = make_paint_sampler(gradient(svg::Gradient::Type::Radial, svg::Spread::Pad), {});
  s.sample(0, 5, c);
  EXPECT_NEAR(c[0], 0.5, 1e-6);
  s.sample(6, 8, c);
  EXPECT_NEAR(c[2], 1.0, 1e-6);
  svg::Paint f = gradient(svg::Gradient::Type::Radial, svg::Spread::Pad);
  f.gradient.focal = {5, 0};
  auto fs = make_paint_sampler(f, {});
  fs.sample(5, 0, c);  // at the focus: t = 0
  EXPECT_NEAR(c[0], 1.0, 1e-6);
  fs.sample(7.5, 0, c);  // half-way from the focus to the circle along +x: t = 0.5
  EXPECT_NEAR(c[0], 0.5, 1e-6);
  fs.sample(-2.5, 0, c);  // half-way towards −x (the circle is at −10, 15 away): t = 0.5
  EXPECT_NEAR(c[0], 0.5, 1e-6);
}

TEST(PaintSampler, degenerate_gradients_use_the_last_stop) {
  float c[4];
  svg::Paint p = gradient(svg::Gradient::Type::Linear, svg::Spread::Pad);
  p.gradient.p1 = p.gradient.p0;
  make_paint_sampler(p, {}).sample(1, 1, c);
  EXPECT_NEAR(c[2], 1.0, 1e-6);
  EXPECT_NEAR(c[0], 0.0, 1e-6);
}
