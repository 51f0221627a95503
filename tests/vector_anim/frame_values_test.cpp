#include "vector_anim/frame_values.h"

#include <gtest/gtest.h>

namespace aniclipart::vector_anim::detail {
namespace {

TEST(round_to, rounds_to_decimals_and_keeps_every_digit_when_negative) {
  EXPECT_EQ(round_to(1.23456, 2), 1.23);
  EXPECT_EQ(round_to(-0.001, 2), 0.0);
  EXPECT_FALSE(std::signbit(round_to(-0.001, 2)));
  EXPECT_EQ(round_to(1.23456, -1), 1.23456);
  EXPECT_EQ(num(round_to(2.0 / 3, 2)), "0.67");
}

TEST(decompose, recomposes_to_the_same_affine) {
  const svg::Affine cases[] = {{1, 0, 0, 1, 0, 0},      {20, 0, 0, 20, 3, 4},     {0, 30, -30, 0, 5, 6},
                               {-1, 0, 0, -1, 2, 2},    {3, 7, 12, -2, -5, 9},    {0.5, 0, 0, 40, 1, 1},
                               {1, 0, 0, -1, 0, 10},    {-2, 0.5, 3, 1, 0, 0}};
  for (const svg::Affine& m : cases) {
    const AffineParts p = decompose(m);
    EXPECT_GT(p.sx, 0);
    const svg::Affine r = compose(p);
    EXPECT_NEAR(r.a, m.a, 1e-12);
    EXPECT_NEAR(r.b, m.b, 1e-12);
    EXPECT_NEAR(r.c, m.c, 1e-12);
    EXPECT_NEAR(r.d, m.d, 1e-12);
    EXPECT_NEAR(r.e, m.e, 1e-12);
    EXPECT_NEAR(r.f, m.f, 1e-12);
  }
}

TEST(rounded_points, rounds_points_only) {
  svg::Scene s;
  svg::Path p;
  p.stroke_style.width = 1.23456;
  p.contours.push_back({{{1.234, 5.678}}, false});
  s.paths.push_back(p);
  const svg::Scene r = rounded_points(s, 1);
  EXPECT_TRUE(r.paths[0].contours[0].points[0] == (svg::Vec2{1.2, 5.7}));
  EXPECT_EQ(r.paths[0].stroke_style.width, 1.23456);
}

}  // namespace
}  // namespace aniclipart::vector_anim::detail
