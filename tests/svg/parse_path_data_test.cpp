#include "aniclipart/svg/parse_path_data.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "test_util.h"

using namespace aniclipart::svg;

namespace {
// The end points of every segment of contour c (the anchors).
std::vector<Vec2> anchors(const Contour& c) {
  std::vector<Vec2> a;
  for (size_t i = 0; i < c.points.size(); i += 3) a.push_back(c.points[i]);
  return a;
}
}  // namespace

TEST(parse_path_data, lines_are_cubics_with_thirds_control_points) {
  const PathData r = parse_path_data("M0 0 L3 6");
  ASSERT_TRUE(r.error.empty());
  ASSERT_EQ(r.contours.size(), 1u);
  const auto& p = r.contours[0].points;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_VEC_EQ(p[0], 0, 0);
  EXPECT_VEC_EQ(p[1], 1, 2);
  EXPECT_VEC_EQ(p[2], 2, 4);
  EXPECT_VEC_EQ(p[3], 3, 6);
  EXPECT_FALSE(r.contours[0].closed);
}

TEST(parse_path_data, relative_commands_and_h_v) {
  const PathData r = parse_path_data("m10 10 h5 v-3 H0 V1 l1 1");
  ASSERT_TRUE(r.error.empty());
  const auto a = anchors(r.contours[0]);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_VEC_EQ(a[1], 15, 10);
  EXPECT_VEC_EQ(a[2], 15, 7);
  EXPECT_VEC_EQ(a[3], 0, 7);
  EXPECT_VEC_EQ(a[4], 0, 1);
  EXPECT_VEC_EQ(a[5], 1, 2);
}

TEST(parse_path_data, implicit_lineto_after_moveto_absolute_and_relative) {
  const PathData abs = parse_path_data("M1 1 2 2 3 1");
  ASSERT_EQ(abs.contours.size(), 1u);
  EXPECT_EQ(anchors(abs.contours[0]).size(), 3u);
  EXPECT_VEC_EQ(anchors(abs.contours[0])[2], 3, 1);
  const PathData rel = parse_path_data("m1 1 2 2 3 1");
  EXPECT_VEC_EQ(anchors(rel.contours[0])[1], 3, 3);
  EXPECT_VEC_EQ(anchors(rel.contours[0])[2], 6, 4);
}

TEST(parse_path_data, compact_numbers_exponents_and_signs) {
  const PathData r = parse_path_data("M1.5.5L-1e-3-2e1 .5-.5+1,+2");
  ASSERT_TRUE(r.error.empty()) << r.error;
  const auto a = anchors(r.contours[0]);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_VEC_EQ(a[0], 1.5, 0.5);
  EXPECT_VEC_EQ(a[1], -0.001, -20);
  EXPECT_VEC_EQ(a[2], 0.5, -0.5);
  EXPECT_VEC_EQ(a[3], 1, 2);
}

TEST(parse_path_data, cubic_and_smooth_cubic_reflection) {
  const PathData r = parse_path_data("M0 0 C1 2 3 4 5 6 S9 10 11 12 s1 1 2 2");
  ASSERT_TRUE(r.error.empty());
  const auto& p = r.contours[0].points;
  ASSERT_EQ(p.size(), 10u);
  EXPECT_VEC_EQ(p[1], 1, 2);
  EXPECT_VEC_EQ(p[2], 3, 4);
  EXPECT_VEC_EQ(p[4], 7, 8);  // reflection of (3,4) about (5,6)
  EXPECT_VEC_EQ(p[5], 9, 10);
  EXPECT_VEC_EQ(p[7], 13, 14);  // reflection of (9,10) about (11,12)
  EXPECT_VEC_EQ(p[8], 12, 13);
  EXPECT_VEC_EQ(p[9], 13, 14);
}

TEST(parse_path_data, smooth_cubic_without_previous_cubic_uses_current_point) {
  const PathData r = parse_path_data("M1 1 L2 2 S5 5 6 6");
  const auto& p = r.contours[0].points;
  EXPECT_VEC_EQ(p[4], 2, 2);
}

TEST(parse_path_data, quadratics_are_raised_exactly) {
  const PathData r = parse_path_data("M0 0 Q3 3 6 0 T12 0");
  ASSERT_TRUE(r.error.empty());
  const auto& p = r.contours[0].points;
  ASSERT_EQ(p.size(), 7u);
  EXPECT_VEC_EQ(p[1], 2, 2);
  EXPECT_VEC_EQ(p[2], 4, 2);
  EXPECT_VEC_EQ(p[3], 6, 0);
  // T reflects (3,3) about (6,0) to (9,-3).
  EXPECT_VEC_EQ(p[4], 8, -2);
  EXPECT_VEC_EQ(p[5], 10, -2);
  EXPECT_VEC_EQ(p[6], 12, 0);
}

TEST(parse_path_data, relative_quadratic_and_t_without_q) {
  const PathData r = parse_path_data("M0 0 q3 3 6 0 M0 0 T3 0");
  ASSERT_EQ(r.contours.size(), 2u);
  EXPECT_VEC_EQ(r.contours[0].points[1], 2, 2);
  // T with no previous quadratic: the control point is the current point: a straight cubic.
  EXPECT_VEC_EQ(r.contours[1].points[1], 0, 0);
  EXPECT_VEC_EQ(r.contours[1].points[2], 1, 0);
}

TEST(parse_path_data, close_path_sets_closed_and_returns_to_start) {
  const PathData r = parse_path_data("M1 1 h4 v4 z l1 0 Z M9 9 z");
  ASSERT_EQ(r.contours.size(), 3u);
  EXPECT_TRUE(r.contours[0].closed);
  EXPECT_EQ(r.contours[0].segment_count(), 2u);  // the closing segment is implied, not added
  EXPECT_VEC_EQ(r.contours[1].points[0], 1, 1);  // after Z a new subpath starts at the start
  EXPECT_VEC_EQ(r.contours[1].points[3], 2, 1);
  EXPECT_TRUE(r.contours[1].closed);
  EXPECT_EQ(r.contours[2].points.size(), 1u);  // "M x y z": a one-point closed contour
  EXPECT_TRUE(r.contours[2].closed);
}

TEST(parse_path_data, lone_moveto_is_dropped) {
  const PathData r = parse_path_data("M1 1 M2 2 L3 3 M4 4");
  ASSERT_EQ(r.contours.size(), 1u);
  EXPECT_VEC_EQ(r.contours[0].points[0], 2, 2);
}

TEST(parse_path_data, packed_arc_flags) {
  const PathData a = parse_path_data("M0 0 a1 1 0 00 1 1");
  const PathData b = parse_path_data("M0 0 a1 1 0 0 0 1 1");
  ASSERT_TRUE(a.error.empty()) << a.error;
  ASSERT_EQ(a.contours.size(), 1u);
  ASSERT_EQ(a.contours[0].points.size(), b.contours[0].points.size());
  for (size_t i = 0; i < a.contours[0].points.size(); ++i) EXPECT_EQ(a.contours[0].points[i], b.contours[0].points[i]);
  const PathData c = parse_path_data("M0 0a1 1 0 1110 0");
  ASSERT_TRUE(c.error.empty());
  EXPECT_VEC_EQ(c.contours[0].points.back(), 10, 0);
}

TEST(parse_path_data, error_keeps_everything_before_it) {
  const PathData r = parse_path_data("M0 0 L1 1 L2 x L3 3");
  EXPECT_FALSE(r.error.empty());
  ASSERT_EQ(r.contours.size(), 1u);
  EXPECT_EQ(r.contours[0].segment_count(), 1u);
  EXPECT_EQ(r.error_offset, 13u);
  EXPECT_FALSE(r.out_of_range);
}

TEST(parse_path_data, must_start_with_moveto) {
  const PathData r = parse_path_data("L1 1");
  EXPECT_FALSE(r.error.empty());
  EXPECT_TRUE(r.contours.empty());
  EXPECT_TRUE(parse_path_data("").contours.empty());
  EXPECT_TRUE(parse_path_data("   ").error.empty());
}

TEST(parse_path_data, bad_arc_flag_is_an_error) {
  const PathData r = parse_path_data("M0 0 L1 1 A1 1 0 2 0 3 3");
  EXPECT_FALSE(r.error.empty());
  EXPECT_EQ(r.contours[0].segment_count(), 1u);
}

TEST(parse_path_data, overflow_is_flagged_out_of_range) {
  const PathData r = parse_path_data("M0 0 L1e400 0");
  EXPECT_TRUE(r.out_of_range);
  const PathData tiny = parse_path_data("M0 0 L1e-400 1");
  EXPECT_TRUE(tiny.error.empty());
  EXPECT_FALSE(tiny.out_of_range);
}

TEST(parse_path_data, nan_and_inf_words_are_flagged_out_of_range) {
  EXPECT_TRUE(parse_path_data("M0 0 L nan 1").out_of_range);
  EXPECT_TRUE(parse_path_data("M0 0 L 1 -Inf").out_of_range);
  EXPECT_FALSE(parse_path_data("M0 0 L x 1").out_of_range);
}

TEST(parse_path_data, million_commands_parse_completely) {
  std::string d = "M0 0";
  d.reserve(10 * 1000000);
  for (int i = 0; i < 1000000; ++i) d += (i % 2) ? " L1 1" : " l1 -1";
  const PathData r = parse_path_data(d);
  EXPECT_TRUE(r.error.empty());
  EXPECT_EQ(r.command_count, 1000001u);
  ASSERT_EQ(r.contours.size(), 1u);
  EXPECT_EQ(r.contours[0].segment_count(), 1000000u);
}
