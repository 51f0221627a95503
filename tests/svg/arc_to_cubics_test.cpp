#include "aniclipart/svg/arc_to_cubics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

using namespace aniclipart::svg;

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Ellipse {
  Vec2 c;
  double rx, ry, rot_deg;
  Vec2 at(double t) const {
    const double p = rot_deg * kPi / 180, ex = rx * std::cos(t), ey = ry * std::sin(t);
    return {c.x + std::cos(p) * ex - std::sin(p) * ey, c.y + std::sin(p) * ex + std::cos(p) * ey};
  }
  // Distance from q to the ellipse, by dense sampling plus local refinement.
  double distance(Vec2 q) const {
    double best = 1e300, bt = 0;
    for (int i = 0; i < 20000; ++i) {
      const double t = 2 * kPi * i / 20000;
      const double d = length(at(t) - q);
      if (d < best) best = d, bt = t;
    }
    double step = 2 * kPi / 20000;
    for (int k = 0; k < 60; ++k, step *= 0.5)
      for (double t : {bt - step, bt + step}) {
        const double d = length(at(t) - q);
        if (d < best) best = d, bt = t;
      }
    return best;
  }
};

// Max distance of the cubics' points (21 per cubic) to the ellipse.
double max_deviation(const std::vector<Cubic>& qs, const Ellipse& e) {
  double m = 0;
  for (const Cubic& q : qs)
    for (int i = 0; i <= 20; ++i) m = std::max(m, e.distance(cubic_point(q, i / 20.0)));
  return m;
}
}  // namespace

TEST(arc_to_cubics, quarter_circle_is_one_cubic_on_the_circle) {
  std::vector<Cubic> out;
  arc_to_cubics({0, 3}, 3, 3, 0, false, true, {3, 0}, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0][0], (Vec2{0, 3}));
  EXPECT_EQ(out[0][3], (Vec2{3, 0}));
  EXPECT_LT(max_deviation(out, Ellipse{{3, 3}, 3, 3, 0}), 1e-3);
}

TEST(arc_to_cubics, sweep_flag_picks_the_other_centre) {
  std::vector<Cubic> out;
  arc_to_cubics({0, 3}, 3, 3, 0, false, false, {3, 0}, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_LT(max_deviation(out, Ellipse{{0, 0}, 3, 3, 0}), 1e-3);
}

TEST(arc_to_cubics, rotated_large_elliptic_arc_lies_on_the_ellipse) {
  const Ellipse e{{10, 10}, 3, 1.5, 30};
  const Vec2 from = e.at(0), to = e.at(200 * kPi / 180);
  std::vector<Cubic> out;
  arc_to_cubics(from, 3, 1.5, 30, true, true, to, out);
  EXPECT_EQ(out.size(), 3u);  // 200 degrees: three pieces of at most 90
  EXPECT_EQ(out.front()[0], from);
  EXPECT_EQ(out.back()[3], to);
  EXPECT_LT(max_deviation(out, e), 1e-3);
  for (size_t i = 1; i < out.size(); ++i) EXPECT_EQ(out[i][0], out[i - 1][3]);
}

TEST(arc_to_cubics, small_arc_flag_takes_the_short_way) {
  const Ellipse e{{10, 10}, 3, 1.5, 30};
  const Vec2 from = e.at(0), to = e.at(200 * kPi / 180);
  std::vector<Cubic> out;
  arc_to_cubics(from, 3, 1.5, 30, false, false, to, out);
  EXPECT_EQ(out.size(), 2u);  // 160 degrees the other way
  EXPECT_LT(max_deviation(out, e), 1e-3);
}

TEST(arc_to_cubics, large_radius_error_is_the_90_degree_cubic_bound) {
  std::vector<Cubic> out;
  arc_to_cubics({0, 100}, 100, 100, 0, false, true, {100, 0}, out);
  ASSERT_EQ(out.size(), 1u);
  // A 90-degree cubic deviates from its circle by at most 2.7e-4 of the radius (as librsvg's).
  EXPECT_LT(max_deviation(out, Ellipse{{100, 100}, 100, 100, 0}), 2.8e-4 * 100);
}

TEST(arc_to_cubics, radii_too_small_are_scaled_up) {
  std::vector<Cubic> out;
  arc_to_cubics({0, 0}, 1, 1, 0, false, true, {6, 0}, out);
  ASSERT_EQ(out.size(), 2u);  // a half circle of radius 3
  EXPECT_LT(max_deviation(out, Ellipse{{3, 0}, 3, 3, 0}), 1e-3);
  EXPECT_EQ(out.back()[3], (Vec2{6, 0}));
}

TEST(arc_to_cubics, zero_radius_is_a_line_and_equal_end_points_nothing) {
  std::vector<Cubic> out;
  arc_to_cubics({0, 0}, 0, 5, 0, false, true, {9, 3}, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_VEC_EQ(out[0][1], 3, 1);
  EXPECT_VEC_EQ(out[0][2], 6, 2);
  out.clear();
  arc_to_cubics({4, 4}, 5, 5, 0, true, true, {4, 4}, out);
  EXPECT_TRUE(out.empty());
}

TEST(arc_to_cubics, negative_radii_use_their_absolute_value) {
  std::vector<Cubic> a, b;
  arc_to_cubics({0, 3}, -3, -3, 0, false, true, {3, 0}, a);
  arc_to_cubics({0, 3}, 3, 3, 0, false, true, {3, 0}, b);
  ASSERT_EQ(a.size(), b.size());
  for (int k = 0; k < 4; ++k) EXPECT_EQ(a[0][k], b[0][k]);
}
