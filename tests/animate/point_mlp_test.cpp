// PointMLP: shapes, parameter count, determinism from the generator, dropout, gradients, load.
#include "aniclipart/animate/point_mlp.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/animate/optimize.h"
#include "aniclipart/core/error.h"

using namespace aniclipart::animate;

namespace {
at::Tensor points(int64_t m) { return at::arange(2 * m, at::kDouble).reshape({m, 2}) * 3.0 + 40; }
}  // namespace

TEST(PointMLP, forwardGivesOneOffsetPerPoint) {
  const PointMLP mlp(points(12), PointMLPOptions{}, make_cpu_generator(1));
  const at::Tensor d = mlp.forward(make_cpu_generator(2));
  EXPECT_EQ(d.sizes(), (std::vector<int64_t>{12, 2}));
  EXPECT_EQ(d.scalar_type(), at::kFloat);
  EXPECT_TRUE(d.isfinite().all().item<bool>());
  // Official initial offsets are small (about 0.1–1 px): no offset beyond a few pixels.
  EXPECT_LT(d.abs().max().item<double>(), 5.0);
  EXPECT_GT(d.abs().max().item<double>(), 1e-4);
}

TEST(PointMLP, parameterCountMatchesTheOfficialLayers) {
  // K = 12 keypoints, cubic: M = 48, h = 128 (reference-implementation.md §3.1: about 0.86 M, the
  // dead embedding (2M·h = 12288) omitted).
  const int64_t m = 48, h = 128;
  const PointMLP mlp(points(m), PointMLPOptions{}, make_cpu_generator(1));
  const int64_t expected = (2 * h + h) + 2 * h + (h * h + h) + (m * h * h + h) + 2 * h + 2 * ((h * h + h) + 2 * h) +
                           (h * 2 * m + 2 * m);
  EXPECT_EQ(mlp.parameter_count(), expected);
  EXPECT_NEAR(static_cast<double>(expected + 2 * m * h), 0.86e6, 0.02e6);
  EXPECT_EQ(mlp.named_parameters().front().first, "project_points.0.weight");
}

TEST(PointMLP, sameGeneratorsGiveIdenticalResults) {
  const PointMLP a(points(8), PointMLPOptions{}, make_cpu_generator(5));
  const PointMLP b(points(8), PointMLPOptions{}, make_cpu_generator(5));
  EXPECT_TRUE(a.forward(make_cpu_generator(9)).equal(b.forward(make_cpu_generator(9))));
  const PointMLP c(points(8), PointMLPOptions{}, make_cpu_generator(6));
  EXPECT_FALSE(a.forward(make_cpu_generator(9)).equal(c.forward(make_cpu_generator(9))));
}

TEST(PointMLP, dropoutIsActiveInTrainingAndOffInEvaluation) {
  const PointMLP a(points(8), PointMLPOptions{}, make_cpu_generator(5));
  EXPECT_FALSE(a.forward(make_cpu_generator(1)).equal(a.forward(make_cpu_generator(2))));
  EXPECT_TRUE(a.forward(c10::nullopt).equal(a.forward(c10::nullopt)));
  PointMLPOptions no_drop;
  no_drop.dropout = 0;
  const PointMLP b(points(8), no_drop, make_cpu_generator(5));
  EXPECT_TRUE(b.forward(make_cpu_generator(1)).equal(b.forward(make_cpu_generator(2))));
  EXPECT_TRUE(b.forward(make_cpu_generator(1)).equal(a.forward(c10::nullopt)));
}

TEST(PointMLP, gradientsReachEveryLayer) {
  const PointMLP mlp(points(6), PointMLPOptions{}, make_cpu_generator(3));
  mlp.forward(make_cpu_generator(4)).pow(2).sum().backward();
  for (const auto& [name, p] : mlp.named_parameters()) {
    ASSERT_TRUE(p.grad().defined()) << name;
    EXPECT_GT(p.grad().abs().sum().item<double>(), 0) << name;
  }
}

TEST(PointMLP, loadCopiesParameters) {
  PointMLP a(points(4), PointMLPOptions{}, make_cpu_generator(1));
  const PointMLP b(points(4), PointMLPOptions{}, make_cpu_generator(2));
  a.load(b.named_parameters());
  EXPECT_TRUE(a.forward(c10::nullopt).equal(b.forward(c10::nullopt)));
  EXPECT_THROW(a.load({}), aniclipart::Error);
}

TEST(PointMLP, normalizeInputDividesBy256) {
  PointMLPOptions raw;
  raw.normalize_input = false;
  raw.dropout = 0;
  PointMLPOptions norm = raw;
  norm.normalize_input = true;
  const PointMLP a(points(4) / 256.0, raw, make_cpu_generator(1));
  const PointMLP b(points(4), norm, make_cpu_generator(1));
  EXPECT_TRUE(at::allclose(a.forward(c10::nullopt), b.forward(c10::nullopt), 1e-6, 1e-7));
}

TEST(sinusoidal_encoding, matchesTheFormula) {
  const at::Tensor pe = sinusoidal_encoding(5, 8);
  EXPECT_NEAR(pe[3][2].item<double>(), std::sin(3 * std::pow(10000.0, -2.0 / 8)), 1e-6);
  EXPECT_NEAR(pe[3][3].item<double>(), std::cos(3 * std::pow(10000.0, -2.0 / 8)), 1e-6);
  EXPECT_NEAR(pe[0][1].item<double>(), 1.0, 1e-7);
}
