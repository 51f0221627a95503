#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/eval/motion_metrics.h"

namespace aniclipart::eval {
namespace {

TEST(MotionVibrancy, StraightLineCubicHasItsChordLength) {
  // Control points on a line at uneven spacing: the curve is the segment (0,0)–(30,40), length 50.
  const at::Tensor c = at::tensor({0.0, 0.0, 3.0, 4.0, 21.0, 28.0, 30.0, 40.0}, at::kDouble).reshape({1, 4, 2});
  EXPECT_NEAR(motion_vibrancy_bezier(c), 50.0, 1e-9);
  // Mean over keypoints: a second, still keypoint halves it.
  const at::Tensor two = at::cat({c, at::full({1, 4, 2}, 7.0, at::kDouble)}, 0);
  EXPECT_NEAR(motion_vibrancy_bezier(two), 25.0, 1e-9);
}

TEST(MotionVibrancy, QuarterCircleArc) {
  // The standard cubic approximation of a quarter circle of radius 100 (k = 0.5523): its length is
  // within 0.03 % of π/2·100 (the approximation's own radial error is 0.027 %).
  const double k = 0.5522847498 * 100;
  const at::Tensor c = at::tensor({100.0, 0.0, 100.0, k, k, 100.0, 0.0, 100.0}, at::kDouble).reshape({1, 4, 2});
  EXPECT_NEAR(motion_vibrancy_bezier(c), M_PI / 2 * 100, 0.03);
}

TEST(MotionVibrancy, PolylineSumsSegments) {
  const at::Tensor k = at::tensor({0.0, 0.0, 3.0, 4.0, 3.0, 4.0, 3.0, 0.0}, at::kDouble).reshape({4, 1, 2});
  EXPECT_NEAR(motion_vibrancy_polyline(k), 5.0 + 0.0 + 4.0, 1e-12);
  EXPECT_EQ(motion_vibrancy_polyline(k.narrow(0, 0, 1)), 0.0);
}

TEST(TemporalConsistency, KnownHausdorffDistance) {
  // Frame 0: {(0,0), (10,0)}; frame 1: {(0,0), (10,0), (10,6)} padded to the same count by repeating.
  // Here P is fixed per animation, so use {(0,0),(10,0),(10,0)} → {(0,0),(10,0),(10,6)}: the farthest
  // point (10,6) is 6 from the first set; every point of the first set is on the second: d_H = 6.
  const at::Tensor p = at::tensor({0.0, 0.0, 10.0, 0.0, 10.0, 0.0, 0.0, 0.0, 10.0, 0.0, 10.0, 6.0}, at::kDouble)
                           .reshape({2, 3, 2});
  EXPECT_NEAR(temporal_consistency(p), 6.0, 1e-12);
  // Mean over pairs: a third, identical frame adds a pair with distance 0.
  const at::Tensor q = at::cat({p, p.narrow(0, 1, 1)}, 0);
  EXPECT_NEAR(temporal_consistency(q), 3.0, 1e-12);
  // A translation by (3, 4) of everything moves every point by 5.
  EXPECT_NEAR(temporal_consistency(at::stack({p[0], p[0] + at::tensor({3.0, 4.0}, at::kDouble)})), 5.0, 1e-12);
}

TEST(GeometricDeviation, RigidMotionHasNone) {
  // A closed hexagon-ish contour and an open zig-zag, rotated by 30°, scaled? no: rigid only.
  std::vector<double> v;
  for (int i = 0; i < 7; ++i) v.push_back(50 + 20 * std::cos(i * 0.9)), v.push_back(60 + 15 * std::sin(i * 0.9));
  for (int i = 0; i < 5; ++i) v.push_back(10.0 * i), v.push_back(i % 2 ? 8.0 : 0.0);
  const at::Tensor rest = at::tensor(v, at::kDouble).reshape({12, 2});
  const double a = M_PI / 6;
  const at::Tensor rot = at::tensor({std::cos(a), std::sin(a), -std::sin(a), std::cos(a)}, at::kDouble).reshape({2, 2});
  const at::Tensor moved = at::matmul(rest, rot) + at::tensor({12.0, -7.0}, at::kDouble);
  const std::vector<PointRun> runs = {{0, 7, true}, {7, 5, false}};
  EXPECT_NEAR(geometric_deviation(at::stack({rest, moved, moved}), runs), 0.0, 1e-12);
  // Curvature: open-run ends have none.
  const at::Tensor k = discrete_curvature(rest, runs);
  EXPECT_TRUE(std::isnan(k[7].item<double>()));
  EXPECT_TRUE(std::isnan(k[11].item<double>()));
  EXPECT_FALSE(std::isnan(k[8].item<double>()));
}

TEST(GeometricDeviation, HandComputedCorner) {
  // Open run (0,0) → (10,0) → (10,10): at the corner θ = π/2, |v−| + |v+| = 20, κ = π/40.
  // Straightened to (0,0) → (10,0) → (20,0): κ = 0, so the deviation is π/40.
  const at::Tensor a = at::tensor({0.0, 0.0, 10.0, 0.0, 10.0, 10.0}, at::kDouble).reshape({3, 2});
  const at::Tensor b = at::tensor({0.0, 0.0, 10.0, 0.0, 20.0, 0.0}, at::kDouble).reshape({3, 2});
  const std::vector<PointRun> runs = {{0, 3, false}};
  EXPECT_NEAR(discrete_curvature(a, runs)[1].item<double>(), M_PI / 40, 1e-12);
  EXPECT_NEAR(geometric_deviation(at::stack({a, b}), runs), M_PI / 40, 1e-12);
  // Scaling ×2 halves the curvature: |π/40 − π/80|.
  EXPECT_NEAR(geometric_deviation(at::stack({a, a * 2}), runs), M_PI / 80, 1e-12);
}

TEST(MotionMetrics, RejectBadShapes) {
  EXPECT_THROW(motion_vibrancy_bezier(at::zeros({2, 1, 2}, at::kDouble)), Error);
  EXPECT_THROW(temporal_consistency(at::zeros({2, 3}, at::kDouble)), Error);
  EXPECT_THROW(discrete_curvature(at::zeros({3, 2}, at::kDouble), {{2, 5, false}}), Error);
}

}  // namespace
}  // namespace aniclipart::eval
