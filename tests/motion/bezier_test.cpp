#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/motion/bezier.h"
#include "aniclipart/motion/bezier_points.h"

namespace aniclipart::motion {
namespace {

// de Casteljau evaluation of one 2-D curve, as an independent reference.
std::pair<double, double> de_casteljau(std::vector<std::pair<double, double>> p, double t) {
  for (size_t r = p.size() - 1; r > 0; --r)
    for (size_t i = 0; i < r; ++i)
      p[i] = {(1 - t) * p[i].first + t * p[i + 1].first, (1 - t) * p[i].second + t * p[i + 1].second};
  return p[0];
}

TEST(SampleBezier, MatchesDeCasteljauForOrdersOneToFive) {
  at::Tensor t = at::linspace(0, 1, 7, at::kDouble);
  for (int n = 1; n <= 5; ++n) {
    at::Tensor cp = at::sin(at::arange(3 * (n + 1) * 2, at::kDouble) * 1.7).mul(40).add(100).reshape({3, n + 1, 2});
    at::Tensor out = sample_bezier(cp, t);
    ASSERT_EQ(out.sizes(), (at::IntArrayRef{7, 3, 2}));
    for (int k = 0; k < 3; ++k) {
      std::vector<std::pair<double, double>> pts;
      for (int i = 0; i <= n; ++i) pts.push_back({cp[k][i][0].item<double>(), cp[k][i][1].item<double>()});
      for (int f = 0; f < 7; ++f) {
        auto [x, y] = de_casteljau(pts, t[f].item<double>());
        EXPECT_NEAR(out[f][k][0].item<double>(), x, 1e-10) << "order " << n;
        EXPECT_NEAR(out[f][k][1].item<double>(), y, 1e-10) << "order " << n;
      }
    }
  }
}

TEST(BernsteinMatrix, RowsSumToOneAndEndpointsInterpolate) {
  at::Tensor t = at::linspace(0, 1, 11, at::kDouble);
  for (int n = 1; n <= 5; ++n) {
    at::Tensor b = bernstein_matrix(t, n);
    ASSERT_EQ(b.sizes(), (at::IntArrayRef{11, n + 1}));
    EXPECT_LT((b.sum(1) - 1).abs().max().item<double>(), 1e-14);
    EXPECT_DOUBLE_EQ(b[0][0].item<double>(), 1.0);
    EXPECT_DOUBLE_EQ(b[10][n].item<double>(), 1.0);
  }
  // Cubic at t = 0.5: 1/8, 3/8, 3/8, 1/8.
  at::Tensor b = bernstein_matrix(at::full({1}, 0.5, at::kDouble), 3);
  EXPECT_DOUBLE_EQ(b[0][1].item<double>(), 0.375);
  EXPECT_DOUBLE_EQ(b[0][3].item<double>(), 0.125);
}

TEST(SampleBezier, GradientsReachControlPoints) {
  at::Tensor cp = at::rand({2, 4, 2}, at::kDouble).set_requires_grad(true);
  at::Tensor t = at::linspace(0, 1, 5, at::kDouble);
  sample_bezier(cp, t).sum().backward();
  ASSERT_TRUE(cp.grad().defined());
  // d Σ_f x(t_f) / d c_i = Σ_f B_i(t_f).
  at::Tensor expect = bernstein_matrix(t, 3).sum(0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(cp.grad()[1][i][0].item<double>(), expect[i].item<double>(), 1e-12);
}

TEST(BernsteinMatrix, RejectsBadArguments) {
  EXPECT_THROW(bernstein_matrix(at::zeros({3}, at::kDouble), 0), Error);
  EXPECT_THROW(bernstein_matrix(at::zeros({3, 1}, at::kDouble), 3), Error);
  EXPECT_THROW(sample_bezier(at::zeros({3, 1, 2}, at::kDouble), at::zeros({2}, at::kDouble)), Error);
}

TEST(SampleBezierPoints, MatchesTheTensorSampling) {
  for (const int64_t order : {1, 3, 5}) {
    const at::Tensor cp = at::randn({7, order + 1, 2}, at::kDouble) * 50;
    const at::Tensor t = at::linspace(0, 1, 9, at::kDouble);
    const at::Tensor expected = sample_bezier(cp, t);  // [9, 7, 2]
    const std::vector<double> control(cp.data_ptr<double>(), cp.data_ptr<double>() + cp.numel());
    const std::vector<double> times(t.data_ptr<double>(), t.data_ptr<double>() + t.numel());
    const std::vector<double> got = sample_bezier_points(control, 7, order, times);
    ASSERT_EQ(static_cast<int64_t>(got.size()), expected.numel());
    const double* e = expected.contiguous().data_ptr<double>();
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], e[i], 1e-10) << "order " << order << " value " << i;
    EXPECT_EQ(got[0], control[0]);  // t = 0 is the first control point exactly
  }
  EXPECT_THROW(sample_bezier_points({0, 0, 1, 1}, 1, 0, {0.5}), Error);
  EXPECT_THROW(sample_bezier_points({0, 0, 1}, 1, 1, {0.5}), Error);
}

}  // namespace
}  // namespace aniclipart::motion
