#include "coverage_kernel.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace aniclipart::raster;

namespace {

// Coverage of a closed polygon over a w×h grid at the origin.
std::vector<double> coverage(const std::vector<std::pair<double, double>>& poly, int w, int h, bool evenodd = false) {
  std::vector<double> acc(static_cast<size_t>(h) * (w + 1), 0.0);
  CoverageGrid<double> g{acc.data(), 0, 0, w, h};
  for (size_t i = 0; i < poly.size(); ++i) {
    auto a = poly[i], b = poly[(i + 1) % poly.size()];
    accumulate_edge<double>(g, a.first, a.second, b.first, b.second);
  }
  std::vector<double> out(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r) {
    resolve_row(acc.data() + r * (w + 1), w, evenodd);
    for (int c = 0; c < w; ++c) out[r * w + c] = acc[r * (w + 1) + c];
  }
  return out;
}

double polygon_area(const std::vector<std::pair<double, double>>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    auto u = p[i], v = p[(i + 1) % p.size()];
    a += u.first * v.second - v.first * u.second;
  }
  return std::fabs(a) / 2;
}

}  // namespace

TEST(accumulate_edge, axis_aligned_rectangle_gives_exact_pixel_areas) {
  // [1.25, 3.5] × [0.5, 2.75]
  auto cov = coverage({{1.25, 0.5}, {3.5, 0.5}, {3.5, 2.75}, {1.25, 2.75}}, 5, 4);
  const double xs[5] = {0, 0.75, 1, 0.5, 0};
  const double ys[4] = {0.5, 1, 0.75, 0};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_NEAR(cov[r * 5 + c], xs[c] * ys[r], 1e-12) << r << "," << c;
}

TEST(accumulate_edge, orientation_does_not_matter) {
  auto a = coverage({{0.3, 0.2}, {4.7, 1.1}, {2.2, 3.9}}, 5, 4);
  auto b = coverage({{2.2, 3.9}, {4.7, 1.1}, {0.3, 0.2}}, 5, 4);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12);
}

TEST(accumulate_edge, summed_coverage_equals_area_of_random_polygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    // A star-shaped polygon around (16, 16): simple, so coverage = area fraction everywhere.
    std::vector<std::pair<double, double>> p;
    const int n = 5 + trial;
    for (int k = 0; k < n; ++k) {
      const double t = 2 * M_PI * (k + 0.5 * u(rng)) / n, r = 4 + 10 * u(rng);
      p.push_back({16 + r * std::cos(t), 16 + r * std::sin(t)});
    }
    auto cov = coverage(p, 32, 32);
    double sum = 0;
    for (double v : cov) {
      EXPECT_GE(v, -1e-12);
      EXPECT_LE(v, 1 + 1e-12);
      sum += v;
    }
    EXPECT_NEAR(sum, polygon_area(p), 1e-9) << "trial " << trial;
  }
}

TEST(accumulate_edge, geometry_left_of_the_grid_carries_cover_into_column_zero) {
  // [-10, 1.5] × [0, 1]: column 0 full, column 1 half.
  auto cov = coverage({{-10, 0}, {1.5, 0}, {1.5, 1}, {-10, 1}}, 3, 1);
  EXPECT_NEAR(cov[0], 1.0, 1e-12);
  EXPECT_NEAR(cov[1], 0.5, 1e-12);
  EXPECT_NEAR(cov[2], 0.0, 1e-12);
}

TEST(accumulate_edge, geometry_right_of_and_outside_the_grid_is_dropped) {
  auto cov = coverage({{2.5, -5}, {40, -5}, {40, 10}, {2.5, 10}}, 3, 2);
  EXPECT_NEAR(cov[0], 0, 1e-12);
  EXPECT_NEAR(cov[1], 0, 1e-12);
  EXPECT_NEAR(cov[2], 0.5, 1e-12);
  EXPECT_NEAR(cov[5], 0.5, 1e-12);
}

TEST(resolve_row, nonzero_and_evenodd_on_nested_squares) {
  // Two nested squares with the same orientation: nonzero fills the inner one, evenodd cuts it out.
  std::vector<std::pair<double, double>> both = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0},
                                                 {1, 1}, {3, 1}, {3, 3}, {1, 3}, {1, 1}};
  auto nz = coverage(both, 4, 4, false);
  auto eo = coverage(both, 4, 4, true);
  EXPECT_NEAR(nz[1 * 4 + 1], 1.0, 1e-12);
  EXPECT_NEAR(eo[1 * 4 + 1], 0.0, 1e-12);
  EXPECT_NEAR(eo[0], 1.0, 1e-12);
}

TEST(coverage_from_winding, clamps_and_folds) {
  EXPECT_DOUBLE_EQ(coverage_from_winding(-0.25, false), 0.25);
  EXPECT_DOUBLE_EQ(coverage_from_winding(2.0, false), 1.0);
  EXPECT_DOUBLE_EQ(coverage_from_winding(1.5, true), 0.5);
  EXPECT_DOUBLE_EQ(coverage_from_winding(2.0, true), 0.0);
  EXPECT_DOUBLE_EQ(coverage_from_winding(3.0, true), 1.0);
}
