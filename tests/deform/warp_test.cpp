#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/warp.h"
#include "aniclipart/deform/warp_scene.h"

#include <cmath>
#include <memory>
#include <vector>

namespace aniclipart::deform {
namespace {

// Two triangles of a unit square scaled by 10.
at::Tensor square() { return at::tensor({0.0, 0.0, 10.0, 0.0, 10.0, 10.0, 0.0, 10.0}, at::kDouble).reshape({4, 2}); }
at::Tensor square_faces() { return at::tensor({0, 1, 2, 0, 2, 3}, at::kLong).reshape({2, 3}); }

TEST(WarpPoints, AffineMotionMovesPointsAffinely) {
  at::Tensor tri = at::tensor({0, 1, 1}, at::kLong);
  at::Tensor bary = at::tensor({0.2, 0.3, 0.5, 1.0, 0.0, 0.0, 0.1, 0.1, 0.8}, at::kDouble).reshape({3, 3});
  at::Tensor rest_pts = warp_points(square().unsqueeze(0), square_faces(), tri, bary)[0];
  EXPECT_NEAR(rest_pts[0][0].item<double>(), 0.3 * 10 + 0.5 * 10, 1e-12);
  EXPECT_NEAR(rest_pts[0][1].item<double>(), 0.5 * 10, 1e-12);
  at::Tensor a = at::tensor({1.2, 0.3, -0.4, 0.9}, at::kDouble).reshape({2, 2});
  at::Tensor moved = at::matmul(square(), a.t()) + at::tensor({5.0, -2.0}, at::kDouble);
  at::Tensor v = at::stack({square(), moved}).set_requires_grad(true);
  at::Tensor out = warp_points(v, square_faces(), tri, bary);
  ASSERT_EQ(out.sizes(), (at::IntArrayRef{2, 3, 2}));
  at::Tensor expect = at::matmul(rest_pts, a.t()) + at::tensor({5.0, -2.0}, at::kDouble);
  EXPECT_LT((out[1] - expect).abs().max().item<double>(), 1e-12);
  // Gradient: each point spreads its barycentric weights onto the corners.
  out.select(-1, 0).sum().backward();
  at::Tensor g = v.grad()[0].select(-1, 0);
  EXPECT_NEAR(g[0].item<double>(), 0.2 + 1.0 + 0.1, 1e-12);  // vertex 0 is corner 0 of both faces
  EXPECT_NEAR(g.sum().item<double>(), 3.0, 1e-12);
}

TEST(WarpLayered, EachPointFollowsItsOwnLayerInSceneOrder) {
  // Layer 0: the square; layer 1: the same square shifted by (100, 0).
  at::Tensor v0 = square().unsqueeze(0), v1 = (square() + at::tensor({100.0, 0.0}, at::kDouble)).unsqueeze(0);
  PointBinding b;
  b.layer = at::tensor({1, 0, 1, 0}, at::kLong);
  b.triangle = at::tensor({0, 0, 1, 1}, at::kLong);
  b.bary = at::tensor({1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0}, at::kDouble).reshape({4, 3});
  at::Tensor out = warp_layered({v0, v1}, {square_faces(), square_faces()}, b)[0];
  EXPECT_TRUE(at::allclose(out, at::tensor({100.0, 0.0, 0.0, 0.0, 100.0, 10.0, 0.0, 10.0}, at::kDouble).reshape({4, 2})));
  b.layer[0] = 2;
  EXPECT_THROW(warp_layered({v0, v1}, {square_faces(), square_faces()}, b), Error);
}

TEST(WarpScene, WritesPointsPerFrameKeepingStructure) {
  svg::Scene s;
  s.width = s.height = 64;
  svg::Path p;
  p.id = "a";
  svg::Contour c;
  c.points = {{1, 1}, {2, 1}, {3, 1}, {4, 1}};
  c.closed = true;
  p.contours = {c, c};
  s.paths = {p};
  EXPECT_EQ(scene_point_count(s), 8);
  at::Tensor pts = at::arange(2 * 8 * 2, at::kDouble).reshape({2, 8, 2});
  const auto frames = warp_scene(s, pts);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].paths[0].id, "a");
  EXPECT_TRUE(frames[1].paths[0].contours[1].closed);
  EXPECT_DOUBLE_EQ(frames[1].paths[0].contours[1].points[3].x, 16 + 14);
  EXPECT_DOUBLE_EQ(frames[1].paths[0].contours[1].points[3].y, 16 + 15);
  EXPECT_DOUBLE_EQ(frames[0].paths[0].contours[0].points[0].y, 1);
  EXPECT_THROW(warp_scene(s, at::zeros({1, 7, 2}, at::kDouble)), Error);
}

TEST(WarpScene, PicturesFollowTheAffineFitOfTheirRectangle) {
  svg::Scene s;
  s.width = s.height = 64;
  svg::Path p;
  svg::Contour c;
  c.points = {{10, 10}, {30, 10}, {30, 20}, {10, 20}};
  p.contours = {c};
  p.fill.kind = svg::Paint::Kind::Image;
  p.fill.image.picture = std::make_shared<svg::Picture>();
  p.fill.image.to_canvas = {5, 0, 0, 5, 10, 10};  // a 4 × 2 picture on the rectangle
  s.paths = {p};
  // A shear, a non-uniform scale and a translation: exact for an affine motion.
  const svg::Affine motion{1.5, 0.2, 0.4, 0.8, 3, -2};
  std::vector<double> v;
  for (const auto& q : c.points) {
    const svg::Vec2 m = motion.apply(q);
    v.push_back(m.x), v.push_back(m.y);
  }
  const auto frames = warp_scene(s, at::tensor(v, at::kDouble).reshape({1, 4, 2}));
  const svg::Affine& g = frames[0].paths[0].fill.image.to_canvas;
  EXPECT_EQ(frames[0].paths[0].fill.image.picture, p.fill.image.picture);  // shared, not copied
  for (const svg::Vec2 q : {svg::Vec2{0, 0}, svg::Vec2{4, 0}, svg::Vec2{1.5, 1.7}}) {
    const svg::Vec2 expected = motion.apply(p.fill.image.to_canvas.apply(q)), got = g.apply(q);
    EXPECT_NEAR(got.x, expected.x, 1e-9);
    EXPECT_NEAR(got.y, expected.y, 1e-9);
  }
}

TEST(WarpScene, GradientsFollowTheirPathsRigidMotion) {
  svg::Scene s;
  s.width = s.height = 64;
  svg::Path p;
  svg::Contour c;
  c.points = {{10, 10}, {20, 10}, {20, 20}, {10, 20}};
  p.contours = {c};
  p.fill.kind = svg::Paint::Kind::Gradient;
  p.fill.gradient.p0 = {0, 0};
  p.fill.gradient.p1 = {1, 0};
  p.fill.gradient.to_canvas = {10, 0, 0, 10, 10, 15};  // objectBoundingBox-like: (0,0)→(10,15), (1,0)→(20,15)
  s.paths = {p};
  // Rotate by 90° about (15, 15), then scale ×2 about the origin and translate by (3, −4).
  const double ang = M_PI / 2, k = 2;
  std::vector<double> v;
  auto motion = [&](svg::Vec2 q) {
    const double x = q.x - 15, y = q.y - 15;
    const double rx = std::cos(ang) * x - std::sin(ang) * y + 15, ry = std::sin(ang) * x + std::cos(ang) * y + 15;
    return svg::Vec2{k * rx + 3, k * ry - 4};
  };
  for (const auto& q : c.points) {
    const svg::Vec2 m = motion(q);
    v.push_back(m.x), v.push_back(m.y);
  }
  const auto frames = warp_scene(s, at::tensor(v, at::kDouble).reshape({1, 4, 2}));
  const svg::Affine& g = frames[0].paths[0].fill.gradient.to_canvas;
  for (const svg::Vec2 q : {svg::Vec2{0, 0}, svg::Vec2{1, 0}, svg::Vec2{0.3, 0.7}}) {
    const svg::Vec2 expected = motion(p.fill.gradient.to_canvas.apply(q)), got = g.apply(q);
    EXPECT_NEAR(got.x, expected.x, 1e-9);
    EXPECT_NEAR(got.y, expected.y, 1e-9);
  }
  // Solid paints and the rest pose are left alone.
  const auto rest = warp_scene(s, at::tensor(std::vector<double>{10, 10, 20, 10, 20, 20, 10, 20}, at::kDouble).reshape({1, 4, 2}));
  const svg::Affine& r = rest[0].paths[0].fill.gradient.to_canvas;
  EXPECT_NEAR(r.a, 10, 1e-12);
  EXPECT_NEAR(r.e, 10, 1e-12);
  EXPECT_NEAR(r.f, 15, 1e-12);
}

}  // namespace
}  // namespace aniclipart::deform
