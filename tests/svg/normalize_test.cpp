#include "aniclipart/svg/normalize.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/geometry.h"
#include "test_util.h"

using namespace aniclipart;
using namespace aniclipart::svg;

namespace {
Scene one_path(double w, double h, std::vector<Vec2> pts, bool closed = false) {
  Scene s;
  s.width = w;
  s.height = h;
  Path p;
  p.element = "path";
  Contour c;
  c.points = std::move(pts);
  c.closed = closed;
  p.contours.push_back(c);
  s.paths.push_back(p);
  return s;
}
std::vector<Vec2> line(Vec2 a, Vec2 b) {
  const Cubic q = line_cubic(a, b);
  return {q[0], q[1], q[2], q[3]};
}
NormalizeOptions no_split() {
  NormalizeOptions o;
  o.max_segment_length = 0;
  return o;
}
}  // namespace

TEST(normalize, uniform_scale_centres_the_canvas) {
  const Scene s = normalize(one_path(512, 256, line({0, 0}, {512, 256})), no_split());
  EXPECT_EQ(s.width, 256);
  EXPECT_EQ(s.height, 256);
  const auto& p = s.paths.at(0).contours.at(0).points;
  EXPECT_VEC_EQ(p[0], 0, 64);  // 512x256 scaled by 1/2 and centred vertically
  EXPECT_VEC_EQ(p[3], 256, 192);
}

TEST(normalize, scales_strokes_dashes_and_gradients) {
  Scene in = one_path(512, 512, line({0, 0}, {10, 0}));
  Path& p = in.paths[0];
  p.stroke.kind = Paint::Kind::Solid;
  p.stroke_style.width = 4;
  p.stroke_style.dashes = {2, 6};
  p.stroke_style.dash_offset = 8;
  p.fill.kind = Paint::Kind::Gradient;
  p.fill.gradient.stops.push_back({});
  p.fill.gradient.to_canvas = Affine{10, 0, 0, 10, 100, 100};
  const Scene s = normalize(in, no_split());
  const Path& q = s.paths.at(0);
  EXPECT_EQ(q.stroke_style.width, 2);
  EXPECT_EQ(q.stroke_style.dashes, (std::vector<double>{1, 3}));
  EXPECT_EQ(q.stroke_style.dash_offset, 4);
  EXPECT_EQ(q.fill.gradient.to_canvas, (Affine{5, 0, 0, 5, 50, 50}));
}

TEST(normalize, drops_close_points_and_snaps) {
  // Segments ending within 0.2 px of the previous kept end are dropped.
  std::vector<Vec2> pts = line({0, 0}, {10, 0});
  for (Vec2 e : {Vec2{10.1, 0}, Vec2{10.25, 0}, Vec2{20, 0}}) {
    const auto l = line(pts.back(), e);
    pts.insert(pts.end(), l.begin() + 1, l.end());
  }
  const Scene s = normalize(one_path(256, 256, pts), no_split());
  const auto& c = s.paths.at(0).contours.at(0);
  ASSERT_EQ(c.segment_count(), 3u);  // 10.1 dropped; 10.25 is 0.25 from 10: kept
  EXPECT_VEC_EQ(c.points[3], 10, 0);
  EXPECT_VEC_EQ(c.points[6], 10.25, 0);
  EXPECT_VEC_EQ(c.points[9], 20, 0);
}

TEST(normalize, zero_length_segments_and_empty_paths_go) {
  std::vector<Vec2> pts = {{5, 5}, {5, 5}, {5, 5}, {5, 5}};
  Scene in = one_path(256, 256, pts);
  const Scene s = normalize(in, no_split());
  EXPECT_TRUE(s.paths.empty());
}

TEST(normalize, closed_contours_get_an_explicit_closing_segment) {
  std::vector<Vec2> pts = line({0, 0}, {10, 0});
  const auto l = line({10, 0}, {10, 10});
  pts.insert(pts.end(), l.begin() + 1, l.end());
  const Scene s = normalize(one_path(256, 256, pts, true), no_split());
  const auto& c = s.paths.at(0).contours.at(0);
  EXPECT_TRUE(c.closed);
  ASSERT_EQ(c.segment_count(), 3u);
  EXPECT_EQ(c.points.back(), c.points.front());
}

TEST(normalize, splits_long_segments_into_equal_parameter_pieces) {
  const Scene s = normalize(one_path(256, 256, line({0, 0}, {12, 0})));  // 12 px, limit 5: 3 pieces
  const auto& c = s.paths.at(0).contours.at(0);
  ASSERT_EQ(c.segment_count(), 3u);
  EXPECT_VEC_NEAR(c.points[3], 4, 0, 1e-12);
  EXPECT_VEC_NEAR(c.points[6], 8, 0, 1e-12);
  EXPECT_VEC_EQ(c.points[9], 12, 0);
  for (size_t i = 0; i < c.segment_count(); ++i) EXPECT_LE(cubic_length(contour_segment(c, i)), 5 + 1e-9);
}

TEST(normalize, every_piece_of_a_curve_is_at_most_the_limit_and_on_the_curve) {
  const Cubic q{Vec2{0, 0}, Vec2{100, 200}, Vec2{-50, 120}, Vec2{200, 40}};
  const Scene s = normalize(one_path(256, 256, {q[0], q[1], q[2], q[3]}));
  const auto& c = s.paths.at(0).contours.at(0);
  const size_t n = c.segment_count();
  EXPECT_EQ(n, static_cast<size_t>(std::ceil(cubic_length(q) / 5)));
  for (size_t i = 0; i < n; ++i) {
    const Cubic piece = contour_segment(c, i);
    const Vec2 mid = cubic_point(piece, 0.5), want = cubic_point(q, (i + 0.5) / n);
    EXPECT_VEC_NEAR(mid, want.x, want.y, 1e-9);
  }
}

TEST(normalize, rejects_bad_options) {
  NormalizeOptions o;
  o.canvas_size = 0;
  EXPECT_THROW(normalize(one_path(10, 10, line({0, 0}, {1, 1})), o), Error);
  Scene empty;
  EXPECT_THROW(normalize(empty), Error);
}
