#include "stroke_outline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "coverage_kernel.h"

using namespace aniclipart;
using namespace aniclipart::raster;

namespace {

// Area covered by the union of the polygons (nonzero), measured with the coverage kernel on a
// 64×64 grid: exact except where pieces overlap inside boundary pixels.
double covered_area(const std::vector<Polygon>& polys) {
  const int w = 64, h = 64;
  std::vector<double> acc(static_cast<size_t>(h) * (w + 1), 0.0);
  CoverageGrid<double> g{acc.data(), 0, 0, w, h};
  for (const auto& p : polys)
    for (size_t i = 0; i < p.size(); ++i)
      accumulate_edge<double>(g, p[i].x, p[i].y, p[(i + 1) % p.size()].x, p[(i + 1) % p.size()].y);
  double sum = 0;
  for (int r = 0; r < h; ++r) {
    resolve_row(acc.data() + r * (w + 1), w, false);
    for (int c = 0; c < w; ++c) sum += acc[r * (w + 1) + c];
  }
  return sum;
}

Polyline line_of(std::vector<svg::Vec2> pts, bool closed = false) {
  Polyline l;
  l.points = std::move(pts);
  l.closed = closed;
  return l;
}

svg::StrokeStyle style(double width, svg::LineCap cap, svg::LineJoin join) {
  svg::StrokeStyle s;
  s.width = width;
  s.cap = cap;
  s.join = join;
  return s;
}

}  // namespace

TEST(stroke_polyline, butt_segment_is_a_rectangle) {
  std::vector<Polygon> polys;
  stroke_polyline(line_of({{10, 10}, {30, 10}}), style(4, svg::LineCap::Butt, svg::LineJoin::Miter), 0.01, polys);
  EXPECT_NEAR(covered_area(polys), 20 * 4, 1e-9);
}

TEST(stroke_polyline, square_caps_extend_by_half_the_width) {
  std::vector<Polygon> polys;
  stroke_polyline(line_of({{10, 10}, {30, 10}}), style(4, svg::LineCap::Square, svg::LineJoin::Miter), 0.01, polys);
  EXPECT_NEAR(covered_area(polys), 24 * 4, 1e-9);
}

TEST(stroke_polyline, round_caps_add_a_disc) {
  std::vector<Polygon> polys;
  stroke_polyline(line_of({{10.3, 20.2}, {40.1, 20.2}}), style(6, svg::LineCap::Round, svg::LineJoin::Miter), 0.001,
                  polys);
  // The arc is an inscribed polygon: it loses at most ⅔·ε·perimeter = 0.0126 px².
  EXPECT_NEAR(covered_area(polys), 29.8 * 6 + M_PI * 9 - 0.006, 0.007);
}

TEST(stroke_polyline, right_angle_miter_and_bevel_joins) {
  const Polyline l = line_of({{10, 10}, {40, 10}, {40, 40}});
  std::vector<Polygon> miter, bevel;
  stroke_polyline(l, style(4, svg::LineCap::Butt, svg::LineJoin::Miter), 0.01, miter);
  stroke_polyline(l, style(4, svg::LineCap::Butt, svg::LineJoin::Bevel), 0.01, bevel);
  // Two 30×4 rectangles meeting at the corner: the outer 2×2 corner square (miter) or half of it (bevel);
  // the inner 2×2 overlap is counted once by the union.
  EXPECT_NEAR(covered_area(miter), 2 * 30 * 4 - 4 + 4, 0.02);
  EXPECT_NEAR(covered_area(bevel), 2 * 30 * 4 - 4 + 2, 0.02);
}

TEST(stroke_polyline, miter_limit_turns_sharp_miters_into_bevels) {
  const Polyline l = line_of({{5, 30}, {55, 32}, {5, 34}});  // a very sharp turn
  std::vector<Polygon> limited, bevel;
  stroke_polyline(l, style(2, svg::LineCap::Butt, svg::LineJoin::Miter), 0.01, limited);
  stroke_polyline(l, style(2, svg::LineCap::Butt, svg::LineJoin::Bevel), 0.01, bevel);
  EXPECT_NEAR(covered_area(limited), covered_area(bevel), 1e-9);
}

TEST(stroke_polyline, closed_square_outline_has_mitered_corners) {
  std::vector<Polygon> polys;
  stroke_polyline(line_of({{10, 10}, {50, 10}, {50, 50}, {10, 50}}, true),
                  style(2, svg::LineCap::Butt, svg::LineJoin::Miter), 0.01, polys);
  EXPECT_NEAR(covered_area(polys), 42 * 42 - 38 * 38, 0.05);
}

TEST(stroke_polyline, zero_length_subpath_draws_round_and_square_caps_only) {
  std::vector<Polygon> round, square, butt;
  stroke_polyline(line_of({{20, 20}}), style(4, svg::LineCap::Round, svg::LineJoin::Miter), 0.001, round);
  stroke_polyline(line_of({{20, 20}}), style(4, svg::LineCap::Square, svg::LineJoin::Miter), 0.001, square);
  stroke_polyline(line_of({{20, 20}}), style(4, svg::LineCap::Butt, svg::LineJoin::Miter), 0.001, butt);
  EXPECT_NEAR(covered_area(round), M_PI * 4, 0.01);
  EXPECT_NEAR(covered_area(square), 16, 1e-9);
  EXPECT_TRUE(butt.empty());
}

TEST(dash_polyline, splits_into_dashes_of_the_pattern) {
  svg::StrokeStyle s;
  s.dashes = {4, 3};
  auto dashes = dash_polyline(line_of({{0, 0}, {10, 0}, {10, 10}}), s);
  // 20 px of line: dashes at [0,4], [7,11], [14,18]
  ASSERT_EQ(dashes.size(), 3u);
  double total = 0;
  for (const auto& d : dashes)
    for (size_t i = 0; i + 1 < d.points.size(); ++i) total += svg::length(d.points[i + 1] - d.points[i]);
  EXPECT_NEAR(total, 4 + 4 + 4, 1e-12);
  // The second dash turns the corner at (10, 0).
  EXPECT_EQ(dashes[0].points.size(), 2u);
  EXPECT_EQ(dashes[1].points.size(), 3u);
  EXPECT_EQ(dashes[1].points[1], (svg::Vec2{10, 0}));
}

TEST(dash_polyline, offset_and_odd_patterns) {
  svg::StrokeStyle s;
  s.dashes = {3};  // odd count repeats: 3 on, 3 off
  s.dash_offset = 1;
  auto dashes = dash_polyline(line_of({{0, 0}, {12, 0}}), s);
  ASSERT_EQ(dashes.size(), 3u);
  EXPECT_NEAR(dashes[0].points.back().x, 2, 1e-12);
  EXPECT_NEAR(dashes[1].points.front().x, 5, 1e-12);
}

TEST(dash_polyline, invalid_patterns_mean_solid) {
  svg::StrokeStyle s;
  s.dashes = {0, 0};
  EXPECT_EQ(dash_polyline(line_of({{0, 0}, {5, 0}}), s).size(), 1u);
  s.dashes = {3, -1};
  EXPECT_EQ(dash_polyline(line_of({{0, 0}, {5, 0}}), s).size(), 1u);
}
