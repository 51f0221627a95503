// Unit tests of the medial tree (medial_tree.cpp): parts and their distance fields, the skeleton as
// one tree, spur pruning, junction merging, zipping fused branches, branches and paths.
#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/rig/medial_tree.h"
#include "aniclipart/rig/silhouette.h"
#include "rig/rig_scenes.h"

namespace aniclipart::rig {
namespace {

Mask mask_of(const svg::Scene& s) { return render_silhouette(s, {}, SilhouetteOptions{}); }

bool is_tree(const MedialTree& t) {
  if (t.edges.size() + 1 != t.nodes.size()) return false;
  const std::vector<int> path = tree_path(t, 0, static_cast<int>(t.nodes.size()) - 1);
  std::vector<bool> seen(t.nodes.size(), false);
  std::vector<int> stack{0};
  const auto adj = t.neighbours();
  seen[0] = true;
  size_t count = 1;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int m : adj[v])
      if (!seen[m]) seen[m] = true, ++count, stack.push_back(m);
  }
  return count == t.nodes.size() && !path.empty();
}

// A hand-made tree: nodes, edges, and a constant radius.
MedialTree make_tree(std::vector<svg::Vec2> nodes, std::vector<std::array<int, 2>> edges, double r) {
  MedialTree t;
  t.nodes = std::move(nodes);
  t.radius.assign(t.nodes.size(), r);
  t.edges = std::move(edges);
  return t;
}

TEST(SplitParts, PartsByDecreasingAreaWithTheirDepth) {
  const svg::Scene s = test::scene_of(
      256, 256, {test::filled(test::circle_contour(60, 60, 20), test::solid(0, 0, 0)),
                 test::filled(test::circle_contour(170, 170, 40), test::solid(0, 0, 0))});
  const auto parts = split_parts(mask_of(s), 4);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[0].area, M_PI * 40 * 40, 0.03 * M_PI * 40 * 40);
  EXPECT_NEAR(parts[1].area, M_PI * 20 * 20, 0.03 * M_PI * 20 * 20);
  EXPECT_NEAR(parts[0].radius_at({170, 170}), 40, 1.0);
  EXPECT_NEAR(parts[0].radius_at({170, 150}), 20, 1.0);
  EXPECT_EQ(parts[0].radius_at({60, 60}), 0);  // the other part's pixels are not this part's
  EXPECT_TRUE(parts[1].contains({60, 60}));
  EXPECT_FALSE(parts[1].contains({100, 60}));
  // A segment from the centre of the small disc to 20 px outside it is half inside.
  EXPECT_NEAR(parts[1].inside_fraction({60, 60}, {100, 60}), 0.5, 0.02);
  EXPECT_EQ(split_parts(mask_of(s), 2000).size(), 1u);  // the small disc is below the area bound
}

TEST(MedialTreeOf, RectangleIsItsMedialSegment) {
  const svg::Scene s = test::scene_of(256, 256, {test::filled(test::polygon_contour({{40, 100}, {216, 100}, {216, 140}, {40, 140}}),
                                                             test::solid(0, 0, 0))});
  const auto parts = split_parts(mask_of(s), 4);
  ASSERT_EQ(parts.size(), 1u);
  MedialTree t = medial_tree(parts[0], 2.5, 4);
  EXPECT_TRUE(is_tree(t));
  for (const auto& p : t.nodes) EXPECT_NEAR(p.y, 120, 1.5);
  for (double r : t.radius) EXPECT_NEAR(r, 20, 1.5);
}

TEST(MedialTreeOf, RingIsCutIntoOneTree) {
  const svg::Scene s = test::ring_scene();
  const auto parts = split_parts(mask_of(s), 4);
  ASSERT_EQ(parts.size(), 1u);
  const MedialTree t = medial_tree(parts[0], 2.5, 4);
  EXPECT_TRUE(is_tree(t));
  EXPECT_GE(t.nodes.size(), 8u);
  for (const auto& p : t.nodes) EXPECT_NEAR(svg::length(p - svg::Vec2{128, 128}), 65, 6);
}

TEST(MedialTreeOf, ThinLimbsKeepTheirSkeleton) {
  // A stick person: limbs of half-width 3 that a 3×3 opening of the 2× mask would thin away.
  const auto parts = split_parts(mask_of(test::stick_person_scene()), 4);
  ASSERT_EQ(parts.size(), 1u);
  MedialTree t = medial_tree(parts[0], 2.5, 4);
  EXPECT_TRUE(is_tree(t));
  prune_spurs(t, 0.8, 4);
  int leaves = 0;
  for (const auto& a : t.neighbours()) leaves += a.size() == 1;
  EXPECT_GE(leaves, 5);  // head, two hands, two feet
}

TEST(PruneSpurs, ShortSpurGoesLongLimbStays) {
  // A path 0–1–2–3 (60 px) with a 3 px spur at 1 and a 30 px limb at 2; radius 5 everywhere.
  MedialTree t = make_tree({{0, 0}, {20, 0}, {40, 0}, {60, 0}, {20, 3}, {40, 30}},
                           {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {2, 5}}, 5);
  prune_spurs(t, 0.8, 4);
  EXPECT_EQ(t.nodes.size(), 5u);
  EXPECT_TRUE(is_tree(t));
  for (const auto& p : t.nodes) EXPECT_FALSE(p.x == 20 && p.y == 3);
  // A path is never pruned.
  MedialTree path = make_tree({{0, 0}, {1, 0}}, {{0, 1}}, 5);
  prune_spurs(path, 0.8, 4);
  EXPECT_EQ(path.nodes.size(), 2u);
}

TEST(MergeJunctions, CloseJunctionsBecomeTheDeepestNode) {
  // Junctions 1 (20, 0) and 2 (24, 0), 4 px apart, radius 6: one junction of degree 4.
  MedialTree t = make_tree({{0, 0}, {20, 0}, {24, 0}, {60, 0}, {20, 40}, {24, -40}},
                           {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {2, 5}}, 6);
  t.radius[2] = 7;
  merge_junctions(t, 1.0);
  ASSERT_EQ(t.nodes.size(), 5u);
  EXPECT_TRUE(is_tree(t));
  const auto adj = t.neighbours();
  int hub = -1;
  for (size_t i = 0; i < adj.size(); ++i)
    if (adj[i].size() == 4) hub = static_cast<int>(i);
  ASSERT_GE(hub, 0);
  EXPECT_EQ(t.nodes[hub].x, 24);
}

TEST(ZipFusedBranches, ParallelBranchesWithoutAGapJoin) {
  // A wide band x ∈ [40, 80] from y = 20 to 200, with a notch at the bottom (two feet): the two
  // branches from the junction at the top run down 10 px apart inside the band until y = 170.
  std::vector<svg::Path> paths{test::filled(test::polygon_contour({{40, 20}, {80, 20}, {80, 200}, {62, 200}, {60, 175},
                                                                   {58, 200}, {40, 200}}),
                                            test::solid(0, 0, 0))};
  const auto parts = split_parts(mask_of(test::scene_of(256, 256, paths)), 4);
  ASSERT_EQ(parts.size(), 1u);
  std::vector<svg::Vec2> nodes{{60, 30}, {60, 20}};
  std::vector<std::array<int, 2>> edges{{0, 1}};
  for (int side = 0; side < 2; ++side) {
    int prev = 0;
    for (int y = 40; y <= 190; y += 10) {
      nodes.push_back({side ? 65.0 : 55.0, static_cast<double>(y)});
      edges.push_back({prev, static_cast<int>(nodes.size()) - 1});
      prev = static_cast<int>(nodes.size()) - 1;
    }
  }
  MedialTree t = make_tree(nodes, edges, 0);
  for (size_t i = 0; i < t.nodes.size(); ++i) t.radius[i] = parts[0].radius_at(t.nodes[i]);
  zip_fused_branches(t, parts[0], 3.0);
  EXPECT_TRUE(is_tree(t));
  // The fork moved down to where the feet part, near the notch.
  const auto adj = t.neighbours();
  double fork_y = 0;
  for (size_t i = 0; i < adj.size(); ++i)
    if (adj[i].size() >= 3) fork_y = std::max(fork_y, t.nodes[i].y);
  EXPECT_GT(fork_y, 150);
}

TEST(TreeBranches, StarHasOneBranchPerArm) {
  const MedialTree t = make_tree({{0, 0}, {10, 0}, {20, 0}, {0, 10}, {0, 20}, {-10, 0}},
                                 {{0, 1}, {1, 2}, {0, 3}, {3, 4}, {0, 5}}, 1);
  const auto branches = tree_branches(t);
  ASSERT_EQ(branches.size(), 3u);
  for (const auto& b : branches) EXPECT_EQ(b.front(), 0);
  EXPECT_EQ(tree_path(t, 2, 4), (std::vector<int>{2, 1, 0, 3, 4}));
  EXPECT_DOUBLE_EQ(path_length(t, tree_path(t, 2, 4)), 40);
  EXPECT_EQ(tree_branches(make_tree({{1, 1}}, {}, 1)).size(), 1u);
}

}  // namespace
}  // namespace aniclipart::rig
