#include "flatten.h"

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

TEST(flatten_contour, stays_within_tolerance_of_a_circle) {
  const double tol = 0.05;
  Polyline line = flatten_contour(test::circle_contour(50, 50, 40), svg::Affine{}, tol);
  EXPECT_TRUE(line.closed);
  ASSERT_GT(line.points.size(), 8u);
  for (size_t i = 0; i < line.points.size(); ++i) {
    const svg::Vec2 a = line.points[i], b = line.points[(i + 1) % line.points.size()];
    const svg::Vec2 m = 0.5 * (a + b);
    // The cubic circle deviates from the true circle by 2.7e-4·r; the chord by at most tol.
    EXPECT_LT(40 - svg::length(m - svg::Vec2{50, 50}), tol + 0.02);
  }
}

TEST(flatten_contour, applies_the_view_transform) {
  Polyline line = flatten_contour(test::polygon_contour({{0, 0}, {1, 0}, {1, 1}}), svg::Affine::scale(2, 3), 0.02);
  ASSERT_EQ(line.points.size(), 3u);
  EXPECT_EQ(line.points[1], (svg::Vec2{2, 0}));
  EXPECT_EQ(line.points[2], (svg::Vec2{2, 3}));
}
