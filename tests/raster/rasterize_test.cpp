#include "aniclipart/raster/rasterize.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/csrc/autograd/autograd.h>

#include <random>

#include "aniclipart/core/error.h"
#include "scene_builders.h"

using namespace aniclipart;
using test::circle_contour;
using test::filled;
using test::masked_scene;
using test::open_contour;
using test::polygon_contour;
using test::scene_of;
using test::solid;
using test::stroked;

namespace {

struct GradCheck {
  double max_abs_err = 0, max_grad = 0;
  double cosine = 0;  ///< cosine similarity of the analytic and finite-difference gradients
};

// Compares autograd's gradient of L = Σ w·render with central finite differences, in double.
// `pieces` fixes the flattening (adaptive piece counts would jump under the finite-difference
// steps). Polylines use 1: a straight cubic cut into collinear pieces makes the stroke's summed
// winding number kink at zero bend angle (inner-side overlaps switch sides), a point where the
// coverage is not differentiable.
GradCheck check_gradients(const svg::Scene& scene, int size, int pieces = 8, int64_t max_coords = 400,
                          double h = 1e-6) {
  raster::RenderOptions o = raster::fit_options(scene, size, size);
  raster::RasterLayout layout = raster::make_layout(scene, o);
  layout.fixed_pieces = pieces;
  at::Tensor pts = raster::scene_points(scene, o.view, at::kDouble).unsqueeze(0).clone();
  at::Tensor col = raster::layer_colors(scene, layout, at::kDouble).clone();
  at::manual_seed(3);
  const at::Tensor w = at::rand({1, size, size, 4}, at::kDouble);
  auto loss = [&](const at::Tensor& p, const at::Tensor& c) { return (raster::rasterize(layout, p, c) * w).sum(); };
  pts.set_requires_grad(true);
  col.set_requires_grad(true);
  auto grads = torch::autograd::grad({loss(pts, col)}, {pts, col});
  GradCheck r;
  at::NoGradGuard no_grad;
  // A closed contour's last point coincides with its first; moving one alone opens a zero-length
  // closing segment whose stroke join has no defined direction (a genuine discontinuity, which
  // bound points never meet: both follow the same triangle). Those coordinates are not perturbed.
  std::vector<bool> coincident(pts.numel(), false);
  {
    const at::Tensor p2 = pts.detach().view({-1, 2});
    for (int64_t i = 0; i < p2.size(0); ++i)
      for (int64_t j = 0; j < p2.size(0); ++j)
        if (i != j && at::equal(p2[i], p2[j])) coincident[2 * i] = coincident[2 * i + 1] = true;
  }
  double dot = 0, nf = 0, na = 0;
  auto compare = [&](at::Tensor x, const at::Tensor& g, bool is_pts) {
    at::Tensor flat = x.detach().clone().view(-1);
    const int64_t n = std::min<int64_t>(flat.numel(), max_coords);
    const int64_t stride = std::max<int64_t>(1, flat.numel() / n);
    for (int64_t i = 0; i < flat.numel(); i += stride) {
      if (is_pts && coincident[i]) continue;
      const double v = flat[i].item<double>();
      flat[i] = v + h;
      at::Tensor xp = flat.view(x.sizes()).clone();
      const double lp = is_pts ? loss(xp, col.detach()).item<double>() : loss(pts.detach(), xp).item<double>();
      flat[i] = v - h;
      at::Tensor xm = flat.view(x.sizes()).clone();
      const double lm = is_pts ? loss(xm, col.detach()).item<double>() : loss(pts.detach(), xm).item<double>();
      flat[i] = v;
      const double fd = (lp - lm) / (2 * h), an = g.view(-1)[i].item<double>();
      r.max_abs_err = std::max(r.max_abs_err, std::fabs(fd - an));
      r.max_grad = std::max(r.max_grad, std::fabs(an));
      dot += fd * an, nf += fd * fd, na += an * an;
    }
  };
  compare(pts, grads[0], true);
  compare(col, grads[1], false);
  r.cosine = dot / std::sqrt(std::max(1e-300, nf * na));
  return r;
}

void expect_close(const GradCheck& r) {
  EXPECT_GT(r.max_grad, 1e-3) << "gradient is zero: the check would be vacuous";
  EXPECT_LT(r.max_abs_err, 1e-6 * std::max(1.0, r.max_grad)) << "max |grad| " << r.max_grad;
}

}  // namespace

TEST(rasterize, gradient_of_a_curved_filled_path_matches_finite_differences) {
  svg::Contour c = circle_contour(12.3, 11.6, 7.7);
  c.points[4] = {9.1, 21.3};  // make it lopsided
  expect_close(check_gradients(scene_of(24, 24, {filled(c, solid(0.8f, 0.2f, 0.1f, 0.9f))}), 24));
}

TEST(rasterize, gradient_with_self_intersection_and_evenodd) {
  svg::Path p = filled(polygon_contour({{3.3, 4.1}, {20.2, 18.7}, {19.6, 3.8}, {4.4, 19.9}}), solid(0.2f, 0.3f, 0.9f));
  expect_close(check_gradients(scene_of(24, 24, {p}), 24));
  p.fill_rule = svg::FillRule::EvenOdd;
  p.contours.push_back(polygon_contour({{8.2, 8.3}, {15.7, 8.9}, {12.1, 15.4}}));
  expect_close(check_gradients(scene_of(24, 24, {p}), 24));
}

TEST(rasterize, gradient_of_overlapping_translucent_paths_and_groups) {
  std::vector<svg::Path> paths{filled(circle_contour(9.2, 10.1, 6.3), solid(1, 0, 0, 0.7f)),
                               filled(polygon_contour({{7.7, 6.2}, {21.3, 8.8}, {14.1, 19.4}}), solid(0, 0.5f, 1, 0.6f)),
                               filled(circle_contour(15.5, 14.4, 5.1), solid(0.3f, 1, 0.2f, 0.8f))};
  svg::Scene s = scene_of(24, 24, paths);
  expect_close(check_gradients(s, 24));
  s.opacity_groups.push_back({"g", 0.6f, -1});
  s.paths[1].opacity_group = s.paths[2].opacity_group = 0;
  expect_close(check_gradients(s, 24));
}

TEST(rasterize, gradient_of_strokes_with_joins_caps_and_dashes) {
  const std::vector<svg::Vec2> zig{{3.2, 4.3}, {11.7, 16.2}, {14.6, 5.9}, {21.1, 19.4}};
  for (auto join : {svg::LineJoin::Miter, svg::LineJoin::Round, svg::LineJoin::Bevel}) {
    for (auto cap : {svg::LineCap::Butt, svg::LineCap::Round, svg::LineCap::Square}) {
      svg::Path p = stroked(open_contour(zig), cap, join, 2.3);
      expect_close(check_gradients(scene_of(24, 24, {p}), 24, 1));
    }
  }
  svg::Path curve = stroked(circle_contour(12.2, 12.1, 7.3), svg::LineCap::Butt, svg::LineJoin::Round, 1.7);
  expect_close(check_gradients(scene_of(24, 24, {curve}), 24));
}

TEST(rasterize, gradient_of_dashed_strokes_holds_dash_positions_fixed) {
  // The analytic gradient keeps each dash at its parameter along the centreline; finite
  // differences also slide the dashes as segment lengths change. The two agree closely but not
  // exactly: the test asserts a cosine similarity of at least 0.95.
  svg::Path dashed = stroked(open_contour({{3.2, 4.3}, {11.7, 16.2}, {14.6, 5.9}, {21.1, 19.4}}), svg::LineCap::Round,
                             svg::LineJoin::Miter, 1.9);
  dashed.stroke_style.dashes = {3.1, 1.7};
  const GradCheck r = check_gradients(scene_of(24, 24, {dashed}), 24, 1);
  EXPECT_GT(r.max_grad, 1e-3);
  EXPECT_GT(r.cosine, 0.95);
}

TEST(rasterize, gradient_of_fill_plus_stroke_with_element_opacity_and_gradient_paint) {
  svg::Path p = filled(circle_contour(12.4, 11.9, 7.2), solid(0.9f, 0.8f, 0.1f));
  p.fill.kind = svg::Paint::Kind::Gradient;
  p.fill.gradient.type = svg::Gradient::Type::Linear;
  p.fill.gradient.p0 = {4.1, 3.2};
  p.fill.gradient.p1 = {19.3, 20.2};
  p.fill.gradient.stops = {{0, {1, 0, 0, 1}}, {1, {0, 0, 1, 0.5f}}};
  p.stroke = solid(0.1f, 0.1f, 0.1f);
  p.stroke_style.width = 1.6;
  p.opacity = 0.7f;
  expect_close(check_gradients(scene_of(24, 24, {p}), 24));
}

TEST(rasterize, gradient_with_near_degenerate_segments) {
  svg::Contour c = polygon_contour({{4.3, 4.2}, {19.6, 5.1}, {19.6 + 1e-7, 5.1 + 1e-7}, {18.2, 19.3}, {5.1, 17.7}});
  c.points[2] = c.points[3];  // a cubic with coincident control points
  expect_close(check_gradients(scene_of(24, 24, {filled(c, solid(0.5f, 0.5f, 0.5f))}), 24));
}

TEST(rasterize, gradient_through_clip_paths_and_masks_matches_finite_differences) {
  // Points of the masked paths, of the clip and mask shapes (nested clip, evenodd clip, luminance
  // mask with a gradient and a translucent grey), and every layer colour.
  expect_close(check_gradients(masked_scene(), 40, 8, 600));
}

TEST(rasterize, clip_and_mask_values_at_pixels) {
  using Role = svg::OpacityGroup::Role;
  // A 10 × 10 red square, clipped to its left half (x < 5): alpha 1 there, 0 to the right, and a
  // pixel straddling the clip edge at x = 5.5 half covered.
  svg::Scene s = scene_of(10, 10, {filled(polygon_contour({{0, 0}, {10, 0}, {10, 10}, {0, 10}}), solid(1, 0, 0)),
                                   filled(polygon_contour({{0, 0}, {5.5, 0}, {5.5, 10}, {0, 10}}), solid(0, 0, 0))});
  s.opacity_groups = {{"host", 1, -1, Role::Content}, {"clip", 1, 0, Role::MaskAlpha}};
  s.paths[0].opacity_group = 0;
  s.paths[1].opacity_group = 1;
  at::Tensor img = raster::render_scene(s, raster::fit_options(s, 10, 10));
  EXPECT_NEAR(img[3][2][3].item<float>(), 1, 1e-6);
  EXPECT_NEAR(img[3][5][3].item<float>(), 0.5, 1e-6);
  EXPECT_NEAR(img[3][7][3].item<float>(), 0, 1e-6);
  EXPECT_NEAR(img[3][2][0].item<float>(), 1, 1e-6);
  // A luminance mask of grey 0.5 (opaque): half the red.
  s.opacity_groups[1].role = Role::MaskLuminance;
  s.paths[1].fill = solid(0.5f, 0.5f, 0.5f);
  img = raster::render_scene(s, raster::fit_options(s, 10, 10));
  EXPECT_NEAR(img[3][2][3].item<float>(), 0.5, 1e-6);
  EXPECT_NEAR(img[3][2][0].item<float>(), 0.5, 1e-6);
  // A mask that covers nothing of a pixel hides it: no mask layer there at all.
  EXPECT_NEAR(img[3][8][3].item<float>(), 0, 1e-6);
}

TEST(rasterize, forward_equals_render_scene_and_batches_frames) {
  svg::Path p = filled(circle_contour(10.4, 9.7, 6.6), solid(0.9f, 0.1f, 0.2f, 0.8f));
  p.stroke = solid(0, 0, 0);
  p.stroke_style.width = 1.5;
  svg::Scene s = scene_of(20, 20, {p});
  const auto o = raster::fit_options(s, 20, 20);
  const at::Tensor ref = raster::render_scene(s, o);
  const auto layout = raster::make_layout(s, o);
  at::Tensor pts = raster::scene_points(s, o.view, at::kFloat);
  at::Tensor frames = at::stack({pts, pts + 2.0f});
  at::Tensor out = raster::rasterize(layout, frames, raster::layer_colors(s, layout, at::kFloat));
  ASSERT_EQ(out.sizes(), (at::IntArrayRef{2, 20, 20, 4}));
  EXPECT_TRUE(at::equal(out[0], ref));
  EXPECT_FALSE(at::equal(out[1], ref));
  // Frame 1 is the scene moved by (2, 2): compare away from the clipped border.
  EXPECT_LT((out[1].slice(0, 4, 18).slice(1, 4, 18) - ref.slice(0, 2, 16).slice(1, 2, 16)).abs().max().item<float>(),
            1e-4);
}

TEST(rasterize, rejects_mismatched_shapes) {
  svg::Scene s = scene_of(8, 8, {filled(circle_contour(4, 4, 3), solid(1, 0, 0))});
  const auto o = raster::fit_options(s, 8, 8);
  const auto layout = raster::make_layout(s, o);
  at::Tensor pts = raster::scene_points(s, o.view, at::kFloat).unsqueeze(0);
  at::Tensor col = raster::layer_colors(s, layout, at::kFloat);
  EXPECT_THROW(raster::rasterize(layout, pts.slice(1, 0, 5), col), Error);
  EXPECT_THROW(raster::rasterize(layout, pts, col.to(at::kDouble)), Error);
  EXPECT_THROW(raster::rasterize(layout, pts.squeeze(0), col), Error);
}
