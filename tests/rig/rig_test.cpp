// rig_scene on hand-made scenes: automatic and given keypoints, quality bounds, binding, bad input.
#include "aniclipart/rig/rig.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "aniclipart/core/error.h"
#include "rig/rig_checks.h"
#include "rig/rig_scenes.h"

namespace aniclipart::rig {
namespace {

using test::animal_bones;
using test::animal_joints;
using test::animal_scene;
using test::human_bones;
using test::human_joints;
using test::human_scene;

TEST(RigScene, HumanWithGivenKeypointsKeepsKAndB) {
  const svg::Scene s = human_scene();
  KeypointInput kp{human_joints(), human_bones()};
  const Rig r = rig_scene(s, RigOptions{}, &kp);
  EXPECT_EQ(r.keypoints.size(), 13u);
  EXPECT_EQ(r.bones.size(), 14u);
  test::expect_valid_rig(s, r, RigOptions{});
  for (size_t i = 0; i < 13; ++i) {
    const auto& v = r.layers[0].mesh.vertices[r.layers[0].keypoint_vertices[i]];
    EXPECT_EQ(v.x, kp.keypoints[i].x);
    EXPECT_EQ(v.y, kp.keypoints[i].y);
  }
}

TEST(RigScene, AnimalWithGivenKeypointsKeepsKAndB) {
  const svg::Scene s = animal_scene();
  KeypointInput kp{animal_joints(), animal_bones()};
  const Rig r = rig_scene(s, RigOptions{}, &kp);
  EXPECT_EQ(r.keypoints.size(), 9u);
  EXPECT_EQ(r.bones.size(), 8u);
  test::expect_valid_rig(s, r, RigOptions{});
}

TEST(RigScene, AutomaticHumanAndAnimal) {
  for (const svg::Scene& s : {human_scene(), animal_scene()}) {
    const auto t0 = std::chrono::steady_clock::now();
    const Rig r = rig_scene(s, RigOptions{});
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("automatic rig: K=%zu B=%zu V=%zu F=%zu in %.1f ms\n", r.keypoints.size(), r.bones.size(),
                r.layers[0].mesh.vertices.size(), r.layers[0].mesh.triangles.size(), ms);
    EXPECT_GE(r.keypoints.size(), 3u);
    EXPECT_LE(r.keypoints.size(), 60u);
    test::expect_valid_rig(s, r, RigOptions{});
  }
}

TEST(RigScene, AutomaticIsDeterministic) {
  const svg::Scene s = animal_scene();
  const Rig a = rig_scene(s, RigOptions{}), b = rig_scene(s, RigOptions{});
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  for (size_t i = 0; i < a.keypoints.size(); ++i) EXPECT_TRUE(a.keypoints[i] == b.keypoints[i]);
  EXPECT_EQ(a.bones, b.bones);
  EXPECT_EQ(a.layers[0].mesh.triangles, b.layers[0].mesh.triangles);
}

TEST(RigScene, DisconnectedPartsAreAllRigged) {
  // Two discs far apart: each must get handles (at least two) and a mesh.
  svg::Scene s = test::scene_of(256, 256, {test::filled(test::circle_contour(60, 128, 35), test::solid(1, 0, 0)),
                                           test::filled(test::circle_contour(190, 128, 30), test::solid(0, 0, 1))});
  const Rig r = rig_scene(s, RigOptions{});
  test::expect_valid_rig(s, r, RigOptions{});
  int left = 0, right = 0;
  for (const auto& k : r.keypoints) (k.x < 128 ? left : right)++;
  EXPECT_GE(left, 2);
  EXPECT_GE(right, 2);
}

TEST(RigScene, ShapeWithHoleIsMeshedAroundIt) {
  svg::Path ring = test::filled(test::circle_contour(128, 128, 80), test::solid(0, 0.5f, 0));
  svg::Contour inner = test::circle_contour(128, 128, 40);
  std::reverse(inner.points.begin(), inner.points.end());
  ring.contours.push_back(inner);
  const svg::Scene s = test::scene_of(256, 256, {ring});
  const Rig r = rig_scene(s, RigOptions{});
  test::expect_valid_rig(s, r, RigOptions{});
  // No triangle centroid in the middle of the hole.
  const auto& m = r.layers[0].mesh;
  for (const auto& t : m.triangles) {
    const svg::Vec2 c = (1.0 / 3) * (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]);
    EXPECT_GT(svg::length(c - svg::Vec2{128, 128}), 25.0);  // the outline grows ~1.5 px into the hole
  }
}

TEST(RigScene, SubdivisionSplitsSegmentsWithoutZeroLengthPieces) {
  const svg::Scene s = animal_scene();
  RigOptions o;
  o.subdivide = true;
  KeypointInput kp{animal_joints(), animal_bones()};
  const Rig r = rig_scene(s, o, &kp);
  size_t before = 0, after = 0;
  for (const auto& p : s.paths)
    for (const auto& c : p.contours) before += c.points.size();
  for (const auto& c : r.contours) {
    after += c.points.size();
    for (size_t i = 0; i + 3 < c.points.size(); i += 3) EXPECT_GT(svg::length(c.points[i + 3] - c.points[i]), 1e-4);
  }
  EXPECT_GT(after, before);
  test::expect_valid_rig(s, r, o, /*same_points=*/false);
}

TEST(RigScene, QualityOptionsAreHonoured) {
  const svg::Scene s = animal_scene();
  RigOptions o;
  o.min_angle = 20.5;  // CGAL guarantees termination up to 20.7°
  o.max_area = 10;
  KeypointInput kp{animal_joints(), animal_bones()};
  const Rig r = rig_scene(s, o, &kp);
  test::expect_valid_rig(s, r, o);
}

// ---- bad input ----

int exit_code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    std::printf("  message: %s\n", e.what());
    return e.exit_code();
  }
  return 0;
}

TEST(RigScene, KeypointOutsideTheShapeIsBadInput) {
  KeypointInput kp{human_joints(), human_bones()};
  kp.keypoints[5] = {10, 10};
  EXPECT_EQ(exit_code_of([&] { rig_scene(human_scene(), RigOptions{}, &kp, {}, "man.svg"); }), 2);
}

TEST(RigScene, DuplicateKeypointsAreBadInput) {
  KeypointInput kp{human_joints(), human_bones()};
  kp.keypoints[4] = kp.keypoints[3];
  EXPECT_EQ(exit_code_of([&] { rig_scene(human_scene(), RigOptions{}, &kp); }), 2);
}

TEST(RigScene, BoneIndexOutOfRangeIsBadInput) {
  KeypointInput kp{human_joints(), human_bones()};
  kp.bones.push_back({3, 13});
  EXPECT_EQ(exit_code_of([&] { rig_scene(human_scene(), RigOptions{}, &kp); }), 2);
}

TEST(RigScene, EmptySilhouetteIsBadInput) {
  svg::Path p = test::filled(test::circle_contour(128, 128, 40), test::solid(1, 0, 0));
  p.fill = svg::Paint{};  // fill none, no stroke
  EXPECT_EQ(exit_code_of([&] { rig_scene(test::scene_of(256, 256, {p}), RigOptions{}); }), 2);
  EXPECT_EQ(exit_code_of([&] { rig_scene(test::scene_of(256, 256, {}), RigOptions{}); }), 2);
  // A sliver thinner than half a pixel covers nothing.
  svg::Path thin = test::filled(test::polygon_contour({{10, 10}, {200, 10}, {200, 10.2}, {10, 10.2}}), test::solid(0, 0, 0));
  EXPECT_EQ(exit_code_of([&] { rig_scene(test::scene_of(256, 256, {thin}), RigOptions{}); }), 2);
}

TEST(RigScene, SelfTouchingOutlineIsRepaired) {
  // Two squares touching at one corner (a bow tie), and a figure eight drawn as one contour.
  svg::Path bow = test::filled(test::polygon_contour({{60, 60}, {128, 60}, {128, 128}, {196, 128}, {196, 196}, {128, 196}, {128, 128}, {60, 128}}),
                               test::solid(0, 0, 0));
  const svg::Scene s = test::scene_of(256, 256, {bow});
  const Rig r = rig_scene(s, RigOptions{});
  test::expect_valid_rig(s, r, RigOptions{});
  svg::Path eight = test::filled(test::polygon_contour({{60, 60}, {196, 196}, {196, 60}, {60, 196}}), test::solid(0, 0, 0));
  const svg::Scene s8 = test::scene_of(256, 256, {eight});
  const Rig r8 = rig_scene(s8, RigOptions{});
  test::expect_valid_rig(s8, r8, RigOptions{});
}

TEST(RigScene, RandomSelfIntersectingShapesNeverCrash) {
  // Random star polygons (self-intersecting, with spikes and slivers) and random curves: each gives a
  // valid rig or a clear Error, never a crash or a hang.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(20, 236), w(0, 1);
  int valid = 0;
  for (int trial = 0; trial < 24; ++trial) {
    std::vector<svg::Path> paths;
    const int np = 1 + trial % 3;
    for (int p = 0; p < np; ++p) {
      std::vector<svg::Vec2> pts;
      const int n = 3 + static_cast<int>(w(rng) * 12);
      for (int i = 0; i < n; ++i) pts.push_back({u(rng), u(rng)});
      svg::Contour c = test::polygon_contour(pts);
      for (size_t k = 1; k < c.points.size(); k += 3)
        if (w(rng) < 0.5) c.points[k] = {u(rng), u(rng)};  // bend some segments
      svg::Path path = test::filled(c, test::solid(0, 0, 0));
      if (w(rng) < 0.3) path.fill_rule = svg::FillRule::EvenOdd;
      paths.push_back(path);
    }
    const svg::Scene s = test::scene_of(256, 256, paths);
    try {
      const Rig r = rig_scene(s, RigOptions{});
      test::expect_valid_rig(s, r, RigOptions{});
      ++valid;
    } catch (const Error& e) {
      EXPECT_FALSE(std::string(e.what()).empty());
      std::printf("  trial %d: %s\n", trial, e.what());
    }
  }
  EXPECT_GE(valid, 20);
}

TEST(RigScene, PointsFarOutsideTheCanvasAreBadInput) {
  svg::Contour c = test::polygon_contour({{60, 60}, {196, 60}, {196, 196}});
  c.points[1] = {5000, -3000};
  EXPECT_EQ(exit_code_of([&] { rig_scene(test::scene_of(256, 256, {test::filled(c, test::solid(0, 0, 0))}), RigOptions{}); }), 2);
}

TEST(RigScene, ControlPointsFarOutsideTheFillAreBound) {
  // A flat cubic whose control points stick out far beyond the painted area.
  svg::Contour c;
  c.closed = true;
  c.points = {{60, 128}, {60, 20}, {196, 20}, {196, 128}, {196, 150}, {60, 150}, {60, 128}};
  const svg::Scene s = test::scene_of(256, 256, {test::filled(c, test::solid(0, 0, 0))});
  const Rig r = rig_scene(s, RigOptions{});
  test::expect_valid_rig(s, r, RigOptions{});
}

TEST(RigScene, KeypointJustOutsideTheFillIsEnclosed) {
  KeypointInput kp{human_joints(), human_bones()};
  kp.keypoints[5] = {88, 154.5};  // wrist tip: the forearm capsule ends at y = 153
  const svg::Scene s = human_scene();
  const Rig r = rig_scene(s, RigOptions{}, &kp);
  test::expect_valid_rig(s, r, RigOptions{});
}

TEST(RigScene, LayersMustPartitionThePaths) {
  const svg::Scene s = human_scene();
  std::vector<LayerSpec> layers{{"a", {0, 1, 2}, {}}, {"b", {2, 3}, {}}};
  EXPECT_EQ(exit_code_of([&] { rig_scene(s, RigOptions{}, nullptr, layers, "l.json"); }), 2);
  layers = {{"a", {0, 1, 2}, {}}};
  EXPECT_EQ(exit_code_of([&] { rig_scene(s, RigOptions{}, nullptr, layers, "l.json"); }), 2);
}

TEST(RigScene, LayerWithOneHandleIsReported) {
  // Given keypoints, a forearm layer holding only its wrist: the rig is made, with a warning.
  const svg::Scene s = human_scene();
  KeypointInput kp{human_joints(), human_bones()};
  std::vector<LayerSpec> layers{{"body", {0, 1, 2, 4, 5, 6, 7, 8, 9}, {0, 1, 2, 3, 4, 6, 7, 8, 9, 10, 11, 12}},
                                {"forearm", {3}, {5}}};
  const Rig r = rig_scene(s, RigOptions{}, &kp, layers);
  test::expect_valid_rig(s, r, RigOptions{});
  EXPECT_FALSE(r.warnings.empty());
}

TEST(RigScene, MinimumAngleAboveCgalBoundTerminatesWithAWarning) {
  const svg::Scene s = human_scene();
  RigOptions o;
  o.min_angle = 30;
  const Rig r = rig_scene(s, o);
  RigOptions relaxed = o;
  relaxed.min_angle = 20;
  test::expect_valid_rig(s, r, relaxed);
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || w.find("smallest mesh angle") != std::string::npos;
  double worst = 180;
  for (int t = 0; t < static_cast<int>(r.layers[0].mesh.triangles.size()); ++t)
    worst = std::min(worst, triangle_min_angle(r.layers[0].mesh, t));
  EXPECT_EQ(warned, worst < 30 - 1e-6);
}

}  // namespace
}  // namespace aniclipart::rig
