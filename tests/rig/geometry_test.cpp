// Unit tests of the geometric stages: skeleton, triangulation, binding, subdivision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/bind_points.h"
#include "aniclipart/rig/silhouette.h"
#include "aniclipart/rig/straight_skeleton.h"
#include "aniclipart/rig/triangulate.h"
#include "raster/scene_builders.h"

namespace aniclipart::rig {
namespace {

OutlinePolygon rect(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};  // positive signed area on raw numbers
}

TEST(InteriorSkeleton, HoleCrossingItsOutlineIsLeftOut) {
  // Rings simplified one by one can cross (this pair comes from an openclipart fairy): CGAL's
  // straight skeleton never finished on it. The hole is dropped and the outer ring's skeleton built.
  OutlinePolygon p;
  p.outer = {{95.25, 251.25}, {87.25, 251.25}, {82.25, 255.75}, {80.25, 246.75}, {84.75, 240.75}, {93.25, 242.25}};
  p.holes = {{{84.25, 252.75}, {93.75, 250.25}, {91.25, 243.75}, {85.75, 242.75}, {82.75, 247.75}}};
  if (signed_area(p.outer) < 0) std::reverse(p.outer.begin(), p.outer.end());
  if (signed_area(p.holes[0]) > 0) std::reverse(p.holes[0].begin(), p.holes[0].end());
  OutlinePolygon alone = p;
  alone.holes.clear();
  const SkeletonGraph g = interior_skeleton(p);
  EXPECT_FALSE(g.nodes.empty());
  EXPECT_EQ(g.nodes.size(), interior_skeleton(alone).nodes.size());
}

TEST(InteriorSkeleton, RectangleGivesItsMedialSegment) {
  const SkeletonGraph g = interior_skeleton(rect(0, 0, 100, 20));
  ASSERT_EQ(g.nodes.size(), 2u);
  ASSERT_EQ(g.edges.size(), 1u);
  for (const auto& p : g.nodes) EXPECT_NEAR(p.y, 10, 1e-9);
  EXPECT_NEAR(std::abs(g.nodes[0].x - g.nodes[1].x), 80, 1e-9);
}

TEST(InteriorSkeleton, NonSimpleOutlineGivesEmptyGraph) {
  OutlinePolygon bow{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}, {}};
  EXPECT_TRUE(interior_skeleton(bow).nodes.empty());
}

TEST(TriangulateOutlines, QualityBoundsHolesAndKeypointVertices) {
  OutlinePolygon p = rect(0, 0, 100, 60);
  p.holes.push_back({{40, 20}, {40, 40}, {60, 40}, {60, 20}});  // CW
  std::vector<int> kv;
  const Mesh m = triangulate_outlines({p}, {{10, 10}, {90, 50}, {20, 45}}, TriangulateOptions{}, &kv);
  ASSERT_EQ(kv.size(), 3u);
  EXPECT_EQ(m.vertices[kv[1]].x, 90);
  double area = 0;
  for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t) {
    EXPECT_LE(triangle_area(m, t), 30 + 1e-9);
    EXPECT_GE(triangle_min_angle(m, t), 20 - 1e-9);
    area += triangle_area(m, t);
    const auto& tri = m.triangles[t];
    const svg::Vec2 c = (1.0 / 3) * (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]);
    EXPECT_FALSE(c.x > 40 && c.x < 60 && c.y > 20 && c.y < 40);
  }
  EXPECT_NEAR(area, 100 * 60 - 400, 1e-6);
}

TEST(TriangulateOutlines, BadKeypointsAreBadInput) {
  EXPECT_THROW(triangulate_outlines({rect(0, 0, 10, 10)}, {{20, 5}}, {}, nullptr), Error);
  EXPECT_THROW(triangulate_outlines({rect(0, 0, 10, 10)}, {{5, 5}, {5, 5}}, {}, nullptr), Error);
  TriangulateOptions tiny;
  tiny.max_area = 1e-4;
  tiny.max_vertices = 5000;
  EXPECT_THROW(triangulate_outlines({rect(0, 0, 10, 10)}, {}, tiny, nullptr), Error);
}

TEST(BindPoints, BarycentricsReproduceAndOutsidePointsStayUnbound) {
  const Mesh m = triangulate_outlines({rect(0, 0, 20, 20)}, {}, TriangulateOptions{}, nullptr);
  const std::vector<svg::Vec2> pts{{0, 0}, {20, 20}, {7.3, 11.1}, {10, 10}, {25, 5}};
  const auto b = bind_points(m, pts);
  for (int i = 0; i < 4; ++i) {
    ASSERT_GE(b[i].triangle, 0);
    EXPECT_NEAR(svg::length(bound_position(m, b[i]) - pts[i]), 0, 1e-9);
  }
  EXPECT_EQ(b[4].triangle, -1);
}

TEST(SubdivideAtMeshEdges, PiecesStayInOneTriangle) {
  const Mesh m = triangulate_outlines({rect(0, 0, 40, 40)}, {}, TriangulateOptions{}, nullptr);
  svg::Contour c = test::open_contour({{2, 3}, {37, 31}});
  c.points[1] = {10, 35};  // a curved cubic
  const auto out = subdivide_at_mesh_edges({c}, m);
  ASSERT_EQ(out.size(), 1u);
  const auto& p = out[0].points;
  EXPECT_GT(p.size(), 4u);
  EXPECT_EQ(p.front().x, 2);
  EXPECT_EQ(p.back().x, 37);
  // Each piece's midpoint lies in the triangle that holds both of its ends' interior neighbours.
  for (size_t s = 0; s + 3 < p.size(); s += 3) {
    EXPECT_GT(svg::length(p[s + 3] - p[s]), 1e-4);
    const svg::Vec2 a = 0.125 * p[s] + 0.375 * p[s + 1] + 0.375 * p[s + 2] + 0.125 * p[s + 3];
    const svg::Vec2 q = 0.5 * (p[s] + a), r = 0.5 * (a + p[s + 3]);
    EXPECT_EQ(bind_points(m, {q})[0].triangle, bind_points(m, {r})[0].triangle);
  }
}

TEST(TraceOutlines, OrientationHolesAndHalfPixelMapping) {
  // A 100×60 square with a square hole, rendered at 2×: the traced rings come back near the true
  // outline (pixel centres, mapped with the ½-pixel offset).
  svg::Path p = test::filled(test::polygon_contour({{50, 50}, {150, 50}, {150, 110}, {50, 110}}), test::solid(0, 0, 0));
  p.contours.push_back(test::polygon_contour({{80, 70}, {80, 90}, {100, 90}, {100, 70}}));
  p.fill_rule = svg::FillRule::EvenOdd;
  const svg::Scene s = test::scene_of(256, 256, {p});
  const Mask mask = render_silhouette(s, {}, SilhouetteOptions{});
  const auto polys = trace_outlines(mask, 0.5, 1, 1);
  ASSERT_EQ(polys.size(), 1u);
  ASSERT_EQ(polys[0].holes.size(), 1u);
  EXPECT_GT(signed_area(polys[0].outer), 0);
  EXPECT_LT(signed_area(polys[0].holes[0]), 0);
  // Rings run through boundary pixel centres: within a quarter canvas pixel (half a mask pixel)
  // of the true outline, so the areas differ by at most perimeter × ¼.
  EXPECT_NEAR(signed_area(polys[0].outer), 100 * 60, 320 * 0.25 + 1);
  EXPECT_NEAR(-signed_area(polys[0].holes[0]), 20 * 20, 80 * 0.25 + 1);
}

TEST(RenderSilhouette, ClipPathsAndMasksStillApply) {
  // A 100×60 square clipped to its left half: the silhouette is the half, and the clip shape
  // itself is not part of it; choosing only the square still brings its clip along.
  using Role = svg::OpacityGroup::Role;
  svg::Scene s = test::scene_of(256, 256,
                                {test::filled(test::polygon_contour({{50, 50}, {150, 50}, {150, 110}, {50, 110}}),
                                              test::solid(0.2f, 0.4f, 0.6f, 0.5f)),
                                 test::filled(test::polygon_contour({{20, 20}, {100, 20}, {100, 200}, {20, 200}}),
                                              test::solid(0, 0, 0))});
  s.opacity_groups = {{"host", 0.5f, -1, Role::Content}, {"clip", 1, 0, Role::MaskAlpha}};
  s.paths[0].opacity_group = 0;
  s.paths[1].opacity_group = 1;
  for (const std::vector<int>& chosen : {std::vector<int>{}, std::vector<int>{0}}) {
    const Mask mask = render_silhouette(s, chosen, SilhouetteOptions{});
    const auto polys = trace_outlines(mask, 0.5, 1, 1);
    ASSERT_EQ(polys.size(), 1u);
    EXPECT_NEAR(signed_area(polys[0].outer), 50 * 60, 220 * 0.25 + 1);  // the clipped half, opaque
  }
}

}  // namespace
}  // namespace aniclipart::rig
