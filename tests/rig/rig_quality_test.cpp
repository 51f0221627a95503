// Unit tests of the rig quality measures (rig_quality.cpp): parts, trees, cross bones, bones inside.
#include <gtest/gtest.h>

#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_quality.h"
#include "rig/rig_scenes.h"

namespace aniclipart::rig {
namespace {

Rig two_parts_rig(std::vector<std::array<int, 2>> bones) {
  KeypointInput kp;
  kp.keypoints = {{40, 80}, {40, 180}, {180, 90}, {180, 170}};
  kp.bones = std::move(bones);
  return rig_scene(test::two_parts_scene(), RigOptions{}, &kp);
}

TEST(AssessRig, OneTreePerPart) {
  const RigQuality q = assess_rig(two_parts_rig({{0, 1}, {2, 3}}));
  EXPECT_EQ(q.parts, 2);
  EXPECT_EQ(q.connected_parts, 2);
  EXPECT_EQ(q.tree_parts, 2);
  EXPECT_EQ(q.cross_bones, 0);
  EXPECT_TRUE(q.one_skeleton_per_part());
  EXPECT_DOUBLE_EQ(q.mean_inside, 1.0);
}

TEST(AssessRig, BoneAcrossPartsAndLoosePoints) {
  const RigQuality cross = assess_rig(two_parts_rig({{0, 1}, {2, 3}, {1, 2}}));
  EXPECT_EQ(cross.cross_bones, 1);
  EXPECT_FALSE(cross.one_skeleton_per_part());
  // The bone from (40, 180) to (180, 90) crosses the gap: well under half of it is inside the mesh.
  EXPECT_LT(cross.bone_inside[2], 0.5);
  EXPECT_LT(cross.min_inside, 0.5);
  const RigQuality loose = assess_rig(two_parts_rig({{0, 1}}));
  EXPECT_EQ(loose.connected_parts, 1);
  EXPECT_FALSE(loose.one_skeleton_per_part());
  EXPECT_FALSE(loose.problems.empty());
}

TEST(AssessRig, CyclesCountOnlyForTemplateFreeRigs) {
  // Three keypoints on the L, joined in a triangle: connected, not a tree.
  KeypointInput kp;
  kp.keypoints = {{40, 80}, {40, 190}, {90, 200}, {180, 90}, {180, 170}};
  kp.bones = {{0, 1}, {1, 2}, {0, 2}, {3, 4}};
  Rig r = rig_scene(test::two_parts_scene(), RigOptions{}, &kp);
  RigQuality q = assess_rig(r);
  EXPECT_EQ(q.connected_parts, 2);
  EXPECT_EQ(q.tree_parts, 1);
  EXPECT_TRUE(q.cycles_allowed);  // given skeletons may have cycles (the official 14 bones do)
  EXPECT_TRUE(q.one_skeleton_per_part());
  r.rig_template = "none";
  q = assess_rig(r);
  EXPECT_FALSE(q.one_skeleton_per_part());
}

TEST(MeanNearestDistance, HandComputed) {
  const std::vector<svg::Vec2> a{{0, 0}, {10, 0}}, b{{0, 3}, {10, 4}, {100, 100}};
  EXPECT_DOUBLE_EQ(mean_nearest_distance(a, b), 3.5);
  EXPECT_NEAR(mean_nearest_distance(b, a), (3 + 4 + std::hypot(90, 100)) / 3, 1e-12);
  EXPECT_EQ(mean_nearest_distance({}, b), 0);
  EXPECT_TRUE(std::isinf(mean_nearest_distance(a, {})));
}

}  // namespace
}  // namespace aniclipart::rig
