#include "aniclipart/svg/shapes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/svg/geometry.h"
#include "test_util.h"

using namespace aniclipart::svg;

TEST(rect_contours, sharp_rect_is_three_lines_and_closed) {
  const auto c = rect_contours(1, 2, 10, 20, 0, 0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].closed);
  ASSERT_EQ(c[0].segment_count(), 3u);
  EXPECT_VEC_EQ(c[0].points[0], 1, 2);
  EXPECT_VEC_EQ(c[0].points[3], 11, 2);
  EXPECT_VEC_EQ(c[0].points[6], 11, 22);
  EXPECT_VEC_EQ(c[0].points[9], 1, 22);
}

TEST(rect_contours, rounded_rect_starts_after_the_corner_and_clamps_radii) {
  const auto c = rect_contours(0, 0, 10, 4, 3, 5);  // ry clamps to 2
  const auto full = rect_contours(0, 0, 10, 8, 3, 2);
  EXPECT_EQ(full[0].segment_count(), 8u);  // 4 sides + 4 quarter arcs
  ASSERT_EQ(c.size(), 1u);
  EXPECT_VEC_EQ(c[0].points[0], 3, 0);
  const Box b = contours_bbox(c);
  EXPECT_NEAR(b.x0, 0, 1e-12);
  EXPECT_NEAR(b.x1, 10, 1e-12);
  EXPECT_NEAR(b.y1, 4, 1e-12);
  EXPECT_EQ(c[0].segment_count(), 6u);  // 2 sides + 4 quarter arcs: ry = h/2 leaves no vertical sides
  // rx = w/2 and ry = h/2: no zero-length sides, a 4-arc ellipse.
  const auto e = rect_contours(0, 0, 10, 4, 5, 2);
  EXPECT_EQ(e[0].segment_count(), 4u);
}

TEST(rect_contours, zero_or_negative_size_disables_rendering) {
  EXPECT_TRUE(rect_contours(0, 0, 0, 5, 0, 0).empty());
  EXPECT_TRUE(rect_contours(0, 0, 5, -1, 0, 0).empty());
}

TEST(ellipse_contours, four_quarters_on_the_ellipse) {
  const auto c = ellipse_contours(10, 20, 3, 2);
  ASSERT_EQ(c.size(), 1u);
  ASSERT_EQ(c[0].segment_count(), 4u);
  EXPECT_TRUE(c[0].closed);
  EXPECT_EQ(c[0].points.front(), c[0].points.back());
  EXPECT_VEC_EQ(c[0].points[0], 13, 20);
  EXPECT_VEC_EQ(c[0].points[3], 10, 22);  // clockwise in y-down: +x, then +y
  for (size_t i = 0; i < 4; ++i)
    for (int k = 0; k <= 10; ++k) {
      const Vec2 p = cubic_point(contour_segment(c[0], i), k / 10.0);
      const double r = std::hypot((p.x - 10) / 3, (p.y - 20) / 2);
      EXPECT_NEAR(r, 1, 1e-3);
    }
  EXPECT_TRUE(ellipse_contours(0, 0, 0, 1).empty());
}

TEST(poly_contours, polyline_polygon_and_odd_coordinates) {
  bool err = false, oor = false;
  const auto pl = poly_contours("0,0 10,0 10,10", false, err, oor);
  ASSERT_EQ(pl.size(), 1u);
  EXPECT_FALSE(err);
  EXPECT_FALSE(pl[0].closed);
  EXPECT_EQ(pl[0].segment_count(), 2u);
  const auto pg = poly_contours("0 0 10 0 10 10 7", true, err, oor);
  EXPECT_TRUE(err);
  ASSERT_EQ(pg.size(), 1u);
  EXPECT_TRUE(pg[0].closed);
  EXPECT_EQ(pg[0].segment_count(), 2u);
  EXPECT_TRUE(poly_contours("5 5", false, err, oor).empty());
  poly_contours("0 0 1e999 1", false, err, oor);
  EXPECT_TRUE(oor);
}

TEST(line_contours, one_open_segment) {
  const auto c = line_contours(0, 0, 3, 3);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c[0].closed);
  EXPECT_EQ(c[0].segment_count(), 1u);
}
