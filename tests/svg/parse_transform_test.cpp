#include "aniclipart/svg/parse_transform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

using namespace aniclipart::svg;

namespace {
Affine parsed(const char* s) {
  Affine a;
  EXPECT_TRUE(parse_transform(s, a)) << s;
  return a;
}
void expect_affine(const Affine& m, double a, double b, double c, double d, double e, double f) {
  EXPECT_NEAR(m.a, a, 1e-12);
  EXPECT_NEAR(m.b, b, 1e-12);
  EXPECT_NEAR(m.c, c, 1e-12);
  EXPECT_NEAR(m.d, d, 1e-12);
  EXPECT_NEAR(m.e, e, 1e-12);
  EXPECT_NEAR(m.f, f, 1e-12);
}
}  // namespace

TEST(parse_transform, matrix) { expect_affine(parsed("matrix(1 2 3 4 5 6)"), 1, 2, 3, 4, 5, 6); }

TEST(parse_transform, translate_with_one_or_two_arguments) {
  expect_affine(parsed("translate(7)"), 1, 0, 0, 1, 7, 0);
  expect_affine(parsed("translate(7,-2)"), 1, 0, 0, 1, 7, -2);
}

TEST(parse_transform, scale_with_one_or_two_arguments) {
  expect_affine(parsed("scale(2)"), 2, 0, 0, 2, 0, 0);
  expect_affine(parsed("scale(2 3)"), 2, 0, 0, 3, 0, 0);
}

TEST(parse_transform, rotate_about_origin_and_about_a_point) {
  expect_affine(parsed("rotate(90)"), 0, 1, -1, 0, 0, 0);
  const Affine r = parsed("rotate(90 10 20)");
  const Vec2 p = r.apply({10, 20});
  EXPECT_EQ(p, (Vec2{10, 20}));  // the centre is fixed
  EXPECT_VEC_NEAR(r.apply({11, 20}), 10, 21, 1e-12);
  const double c = std::cos(30 * M_PI / 180), s = std::sin(30 * M_PI / 180);
  expect_affine(parsed("rotate(30)"), c, s, -s, c, 0, 0);
}

TEST(parse_transform, skew_x_and_y) {
  expect_affine(parsed("skewX(45)"), 1, 0, 1, 1, 0, 0);
  expect_affine(parsed("skewY(45)"), 1, 1, 0, 1, 0, 0);
}

TEST(parse_transform, list_applies_rightmost_first) {
  // translate(10) scale(2): x -> 2x + 10.
  const Affine t = parsed("translate(10) scale(2)");
  EXPECT_VEC_EQ(t.apply({1, 1}), 12, 2);
  const Affine u = parsed("scale(2),translate(10)");
  EXPECT_VEC_EQ(u.apply({1, 1}), 22, 2);
}

TEST(parse_transform, whitespace_and_commas_anywhere) {
  expect_affine(parsed("  translate( 1 , 2 )  ,  scale ( 3 )\n"), 3, 0, 0, 3, 1, 2);
  expect_affine(parsed("matrix(1,0,0,1,-1.5e1,.5)"), 1, 0, 0, 1, -15, 0.5);
  expect_affine(parsed(""), 1, 0, 0, 1, 0, 0);
}

TEST(parse_transform, syntax_errors_leave_output_untouched) {
  Affine a = Affine::translate(3, 4);
  for (const char* bad : {"matrix(1 2 3)", "translate()", "rotate(1 2)", "foo(1)", "scale(1", "translate(1) x",
                          "scale(1e400)", "skewX(a)", "rotate(1 2 3 4)"}) {
    EXPECT_FALSE(parse_transform(bad, a)) << bad;
    EXPECT_EQ(a, Affine::translate(3, 4)) << bad;
  }
}
