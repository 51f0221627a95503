#include "aniclipart/guidance/augment.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "aniclipart/core/error.h"

namespace g = aniclipart::guidance;

namespace {

at::Generator seeded(uint64_t seed) {
  at::Generator gen = at::detail::createCPUGenerator(seed);
  return gen;
}

// (x, y) → the homography image of (x, y) under torchvision's coefficient convention.
std::array<double, 2> apply_h(const std::array<double, 8>& c, double x, double y) {
  const double den = c[6] * x + c[7] * y + 1.0;
  return {(c[0] * x + c[1] * y + c[2]) / den, (c[3] * x + c[4] * y + c[5]) / den};
}

// A frame whose value is linear in the pixel indices: I[y][x] = a·x + b·y + c0 (per channel c0 differs).
// Bilinear interpolation reproduces it exactly at any interior position.
at::Tensor linear_image(int64_t h, int64_t w, double a, double b) {
  at::Tensor img = at::empty({1, 3, h, w}, at::kDouble);
  auto A = img.accessor<double, 4>();
  for (int64_t ch = 0; ch < 3; ++ch)
    for (int64_t y = 0; y < h; ++y)
      for (int64_t x = 0; x < w; ++x) A[0][ch][y][x] = a * x + b * y + 0.1 * ch;
  return img;
}

}  // namespace

TEST(sample_augment, draws_stay_within_torchvision_ranges_and_cover_them) {
  at::Generator gen = seeded(3);
  const int64_t H = 256, W = 256;
  std::set<int64_t> tl_x, br_y, sides;
  for (int i = 0; i < 2000; ++i) {
    const g::AugmentParams p = g::sample_augment(H, W, gen);
    ASSERT_TRUE(p.perspective);
    ASSERT_TRUE(p.crop);
    // Corners move inward by integers in [0, ⌊0.5·128⌋] = [0, 64] on each axis.
    const auto& e = p.endpoints;
    ASSERT_TRUE(e[0][0] >= 0 && e[0][0] <= 64 && e[0][1] >= 0 && e[0][1] <= 64);
    ASSERT_TRUE(e[1][0] >= 191 && e[1][0] <= 255 && e[1][1] >= 0 && e[1][1] <= 64);
    ASSERT_TRUE(e[2][0] >= 191 && e[2][0] <= 255 && e[2][1] >= 191 && e[2][1] <= 255);
    ASSERT_TRUE(e[3][0] >= 0 && e[3][0] <= 64 && e[3][1] >= 191 && e[3][1] <= 255);
    EXPECT_EQ(p.startpoints[2][0], 255);
    EXPECT_EQ(p.startpoints[2][1], 255);
    tl_x.insert(e[0][0]);
    br_y.insert(e[2][1]);
    // Square crop (ratio 1) of side round(256·√U(0.4, 1)) ∈ [162, 256], inside the image.
    ASSERT_EQ(p.crop_height, p.crop_width);
    ASSERT_TRUE(p.crop_height >= 162 && p.crop_height <= 256) << p.crop_height;
    ASSERT_TRUE(p.crop_top >= 0 && p.crop_top + p.crop_height <= H);
    ASSERT_TRUE(p.crop_left >= 0 && p.crop_left + p.crop_width <= W);
    sides.insert(p.crop_height);
  }
  // Every value of the 65-value corner range occurs (2000 draws), and the crop sides span their range.
  EXPECT_EQ(tl_x.size(), 65u);
  EXPECT_EQ(*tl_x.begin(), 0);
  EXPECT_EQ(*tl_x.rbegin(), 64);
  EXPECT_EQ(*br_y.begin(), 191);
  EXPECT_EQ(*br_y.rbegin(), 255);
  EXPECT_LE(*sides.begin(), 165);
  EXPECT_GE(*sides.rbegin(), 254);
}

TEST(sample_augment, same_seed_same_parameters_and_odd_sizes) {
  at::Generator a = seeded(42), b = seeded(42);
  for (int i = 0; i < 5; ++i) {
    const g::AugmentParams p = g::sample_augment(64, 96, a), q = g::sample_augment(64, 96, b);
    EXPECT_EQ(p.endpoints, q.endpoints);
    EXPECT_EQ(p.crop_top, q.crop_top);
    EXPECT_EQ(p.crop_left, q.crop_left);
    EXPECT_EQ(p.crop_height, q.crop_height);
  }
  // Non-square 64 × 96: x moves by ≤ ⌊0.5·48⌋ = 24, y by ≤ 16; the square crop fits the short side.
  at::Generator c = seeded(1);
  for (int i = 0; i < 300; ++i) {
    const g::AugmentParams p = g::sample_augment(64, 96, c);
    ASSERT_LE(p.endpoints[0][0], 24);
    ASSERT_LE(p.endpoints[0][1], 16);
    ASSERT_GE(p.endpoints[2][0], 96 - 24 - 1);
    ASSERT_GE(p.endpoints[2][1], 64 - 16 - 1);
    ASSERT_EQ(p.crop_height, p.crop_width);
    ASSERT_LE(p.crop_height, 64);
  }
  g::AugmentOptions off;
  off.perspective = false;
  off.crop = false;
  const g::AugmentParams id = g::sample_augment(8, 8, c, off);
  EXPECT_FALSE(id.perspective);
  EXPECT_FALSE(id.crop);
  EXPECT_THROW(g::sample_augment(0, 8, c), aniclipart::Error);
  g::AugmentOptions bad;
  bad.crop_scale = {0.9, 0.5};
  EXPECT_THROW(g::sample_augment(8, 8, c, bad), aniclipart::Error);
}

TEST(apply_augment, identity_parameters_reproduce_the_input) {
  at::manual_seed(0);
  const at::Tensor x = at::rand({3, 3, 16, 24});
  EXPECT_TRUE(at::equal(g::apply_augment(x, g::AugmentParams::identity(16, 24)), x));
  // A perspective whose corners stay put and a full-image crop: pixel centres resample to themselves.
  g::AugmentParams p = g::AugmentParams::identity(16, 24);
  p.perspective = true;
  p.crop = true;
  EXPECT_TRUE(at::allclose(g::apply_augment(x, p), x, 0, 1e-5));
  EXPECT_THROW(g::apply_augment(x, g::AugmentParams::identity(16, 16)), aniclipart::Error);
}

TEST(perspective_coefficients, maps_end_corners_to_start_corners) {
  // Translation by (3, 5): an output pixel (x, y) samples the input at (x − 3, y − 5).
  const std::array<std::array<int64_t, 2>, 4> start{{{0, 0}, {31, 0}, {31, 31}, {0, 31}}};
  const std::array<std::array<int64_t, 2>, 4> shifted{{{3, 5}, {34, 5}, {34, 36}, {3, 36}}};
  const auto t = g::perspective_coefficients(start, shifted);
  const std::array<double, 8> want{1, 0, -3, 0, 1, -5, 0, 0};
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(t[k], want[k], 1e-12) << k;
  // A general quadrilateral: the solved homography sends every end corner to its start corner.
  const std::array<std::array<int64_t, 2>, 4> end{{{7, 3}, {28, 9}, {25, 30}, {2, 22}}};
  const auto c = g::perspective_coefficients(start, end);
  for (int i = 0; i < 4; ++i) {
    const auto q = apply_h(c, static_cast<double>(end[i][0]), static_cast<double>(end[i][1]));
    EXPECT_NEAR(q[0], static_cast<double>(start[i][0]), 1e-9) << i;
    EXPECT_NEAR(q[1], static_cast<double>(start[i][1]), 1e-9) << i;
  }
  EXPECT_GT(std::abs(c[6]) + std::abs(c[7]), 1e-4);  // a true perspective (not affine)
}

TEST(apply_augment, perspective_samples_where_torchvision_does) {
  const int64_t H = 32, W = 32;
  const double a = 0.013, b = 0.021;
  const at::Tensor img = linear_image(H, W, a, b);  // [1, 3, 32, 32] double
  g::AugmentParams p = g::AugmentParams::identity(H, W);
  p.perspective = true;
  p.fill = 1.0;
  p.endpoints = {{{7, 3}, {28, 9}, {25, 30}, {2, 22}}};
  const at::Tensor out = g::apply_augment(img, p);
  const auto c = g::perspective_coefficients(p.startpoints, p.endpoints);
  int checked = 0;
  for (int64_t y = 0; y < H; y += 3) {
    for (int64_t x = 0; x < W; x += 3) {
      // torchvision's _perspective_grid evaluates the homography at the pixel centre (x + 0.5, y + 0.5) and
      // grid_sample (align_corners=False) reads the input at continuous index position (u − 0.5, v − 0.5).
      const auto uv = apply_h(c, x + 0.5, y + 0.5);
      const double u = uv[0] - 0.5, v = uv[1] - 0.5;
      for (int64_t ch = 0; ch < 3; ++ch) {
        const double got = out[0][ch][y][x].item<double>();
        if (u >= 0 && u <= W - 1 && v >= 0 && v <= H - 1) {
          EXPECT_NEAR(got, a * u + b * v + 0.1 * ch, 1e-9) << x << "," << y;
          ++checked;
        } else if (u < -1 || u > W || v < -1 || v > H) {
          EXPECT_EQ(got, 1.0) << "white fill at " << x << "," << y;  // wholly outside: mask 0
        }
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(apply_augment, crop_resizes_bilinearly_without_antialias) {
  const int64_t H = 32, W = 32;
  const double a = 0.011, b = -0.007;
  const at::Tensor img = linear_image(H, W, a, b);
  g::AugmentParams p = g::AugmentParams::identity(H, W);
  p.crop = true;
  p.crop_top = 5;
  p.crop_left = 9;
  p.crop_height = p.crop_width = 20;
  const at::Tensor out = g::apply_augment(img, p);
  ASSERT_EQ(out.sizes(), img.sizes());
  const double s = 20.0 / 32.0;  // source step per output pixel (align_corners=False)
  for (int64_t y = 0; y < H; y += 5)
    for (int64_t x = 0; x < W; x += 5) {
      const double sx = std::max(0.0, (x + 0.5) * s - 0.5), sy = std::max(0.0, (y + 0.5) * s - 0.5);
      EXPECT_NEAR(out[0][1][y][x].item<double>(), a * (9 + sx) + b * (5 + sy) + 0.1, 1e-12) << x << "," << y;
    }
}

TEST(apply_augment, gradient_matches_central_differences_in_double) {
  at::manual_seed(5);
  const int64_t H = 10, W = 12;
  const at::Tensor x0 = at::rand({2, 3, H, W}, at::kDouble);
  g::AugmentParams p = g::AugmentParams::identity(H, W);
  p.perspective = true;
  p.endpoints = {{{2, 1}, {10, 0}, {9, 8}, {1, 9}}};
  p.crop = true;
  p.crop_top = 1;
  p.crop_left = 2;
  p.crop_height = p.crop_width = 7;
  const at::Tensor wts = at::randn({2, 3, H, W}, at::kDouble);
  auto objective = [&](const at::Tensor& x) { return (g::apply_augment(x, p) * wts).sum(); };
  at::Tensor x = x0.clone().requires_grad_(true);
  objective(x).backward();
  const at::Tensor grad = x.grad();
  ASSERT_TRUE(grad.defined());
  EXPECT_GT(grad.abs().sum().item<double>(), 0.0);
  const double eps = 1e-6;
  at::NoGradGuard no_grad;
  const at::Tensor flat = x0.reshape({-1});
  for (int64_t i = 0; i < flat.numel(); ++i) {
    at::Tensor xp = x0.clone(), xm = x0.clone();
    xp.view({-1})[i] += eps;
    xm.view({-1})[i] -= eps;
    const double fd = (objective(xp).item<double>() - objective(xm).item<double>()) / (2 * eps);
    ASSERT_NEAR(grad.view({-1})[i].item<double>(), fd, 1e-7) << "entry " << i;
  }
}
