#include "flatten.h"
#include "layer_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scene_builders.h"

using namespace aniclipart;
using namespace aniclipart::raster;

TEST(cubic_piece_count, straight_segments_need_one_piece) {
  EXPECT_EQ(cubic_piece_count({0, 0}, {1, 0}, {2, 0}, {3, 0}, 0.02), 1);
}

TEST(cubic_piece_count, grows_with_curvature_and_is_bounded) {
  const int small = cubic_piece_count({0, 0}, {0, 10}, {10, 10}, {10, 0}, 0.05);
  const int big = cubic_piece_count({0, 0}, {0, 100}, {100, 100}, {100, 0}, 0.05);
  EXPECT_GT(big, small);
  EXPECT_LE(cubic_piece_count({0, 0}, {0, 1e9}, {1e9, 1e9}, {1e9, 0}, 0.05), 256);
}

namespace {
std::vector<double> as_array(const svg::Contour& c) {
  std::vector<double> a;
  for (const auto& p : c.points) a.insert(a.end(), {p.x, p.y});
  return a;
}
}  // namespace

TEST(flatten_span, stays_within_tolerance_of_a_circle) {
  const double tol = 0.05;
  const svg::Contour circle = test::circle_contour(50, 50, 40);
  const std::vector<double> pts = as_array(circle);
  const ContourSpan span{0, static_cast<int64_t>(circle.points.size()), true};
  const auto flat = flatten_span<double>(span, pts.data(), tol, 0, true, true);
  ASSERT_GT(flat.size(), 8u);
  for (size_t i = 0; i < flat.size(); ++i) {
    const FlatVertex a = flat[i], b = flat[(i + 1) % flat.size()];
    const svg::Vec2 m{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    // The cubic circle deviates from the true circle by 2.7e-4·r; the chord by at most tol.
    EXPECT_LT(40 - svg::length(m - svg::Vec2{50, 50}), tol + 0.02);
  }
  // With dedupe the closing vertex (equal to the first) is dropped; fills keep it.
  EXPECT_EQ(flatten_span<double>(span, pts.data(), tol, 0, true, false).size(), flat.size() + 1);
}

TEST(flatten_span, vertices_are_bernstein_combinations_of_the_control_points) {
  std::vector<double> pts = {0, 0, 2, 6, 8, 6, 10, 0};
  const auto flat = flatten_span<double>(ContourSpan{0, 4, false}, pts.data(), 0.02, 4, false, false);
  ASSERT_EQ(flat.size(), 5u);
  EXPECT_EQ(flat[0].c, 0);
  EXPECT_EQ(flat[2].c, 0);
  EXPECT_DOUBLE_EQ(flat[2].t, 0.5);
  EXPECT_DOUBLE_EQ(flat[2].x, 5);    // (0 + 3·2 + 3·8 + 10) / 8
  EXPECT_DOUBLE_EQ(flat[2].y, 4.5);  // (0 + 3·6 + 3·6 + 0) / 8
  EXPECT_EQ(flat[4].c, 3);
  EXPECT_DOUBLE_EQ(flat[4].t, 0);
}
