#include "aniclipart/svg/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

using namespace aniclipart::svg;

TEST(cubic_bbox, uses_extrema_not_control_points) {
  const Cubic q{Vec2{0, 0}, Vec2{0, 4}, Vec2{4, 4}, Vec2{4, 0}};
  const Box b = cubic_bbox(q);
  EXPECT_DOUBLE_EQ(b.x0, 0);
  EXPECT_DOUBLE_EQ(b.x1, 4);
  EXPECT_DOUBLE_EQ(b.y0, 0);
  EXPECT_DOUBLE_EQ(b.y1, 3);  // the curve's maximum, not the control points' 4
}

TEST(contours_bbox, empty_and_single_point) {
  EXPECT_TRUE(contours_bbox({}).empty());
  Contour c;
  c.points = {{2, 3}};
  const Box b = contours_bbox({c});
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(b.width(), 0);
}

TEST(cubic_length, straight_line_and_quarter_circle) {
  EXPECT_NEAR(cubic_length(line_cubic({0, 0}, {3, 4})), 5, 1e-12);
  // Quarter circle of radius 1 by the standard cubic (k = 0.5523): length = pi/2 within the
  // approximation's radius error (about 2.7e-4).
  const double k = 4.0 / 3.0 * (std::sqrt(2.0) - 1);
  const Cubic q{Vec2{1, 0}, Vec2{1, k}, Vec2{k, 1}, Vec2{0, 1}};
  EXPECT_NEAR(cubic_length(q), M_PI / 2, 3e-4);
  EXPECT_EQ(cubic_length(Cubic{Vec2{1, 1}, Vec2{1, 1}, Vec2{1, 1}, Vec2{1, 1}}), 0);
}

TEST(cubic_length, matches_a_dense_polyline) {
  const Cubic q{Vec2{0, 0}, Vec2{10, 30}, Vec2{-20, 5}, Vec2{7, -3}};
  double poly = 0;
  Vec2 prev = q[0];
  for (int i = 1; i <= 200000; ++i) {
    const Vec2 p = cubic_point(q, i / 200000.0);
    poly += length(p - prev);
    prev = p;
  }
  EXPECT_NEAR(cubic_length(q), poly, 1e-6);
}

TEST(cubic_piece, pieces_reproduce_the_curve) {
  const Cubic q{Vec2{0, 0}, Vec2{10, 30}, Vec2{-20, 5}, Vec2{7, -3}};
  const Cubic a = cubic_piece(q, 0, 0.25), b = cubic_piece(q, 0.25, 1);
  EXPECT_EQ(a[0], q[0]);
  EXPECT_EQ(b[3], q[3]);
  EXPECT_EQ(a[3], b[0]);
  for (double t : {0.0, 0.3, 0.5, 0.9, 1.0}) {
    const Vec2 pa = cubic_point(a, t), qa = cubic_point(q, 0.25 * t);
    EXPECT_VEC_NEAR(pa, qa.x, qa.y, 1e-12);
    const Vec2 pb = cubic_point(b, t), qb = cubic_point(q, 0.25 + 0.75 * t);
    EXPECT_VEC_NEAR(pb, qb.x, qb.y, 1e-12);
  }
}
