// Automatic rigs of hand-made figures (detect_keypoints.cpp, human_template.cpp): one skeleton per
// part with bones inside the shape, the person template where a person is drawn, template-free
// trees elsewhere, and fallbacks that say why.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/human_template.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_quality.h"
#include "rig/rig_checks.h"
#include "rig/rig_scenes.h"

namespace aniclipart::rig {
namespace {

double nearest(const std::vector<svg::Vec2>& pts, svg::Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : pts) best = std::min(best, svg::length(q - p));
  return best;
}

int index_of(const Rig& r, const std::string& name) {
  const auto it = std::find(r.keypoint_names.begin(), r.keypoint_names.end(), name);
  return it == r.keypoint_names.end() ? -1 : static_cast<int>(it - r.keypoint_names.begin());
}

// The properties every automatic rig must have: valid, one skeleton per mesh part (a tree without
// a template), bones ≥ 95 % inside the mesh on average and none below 75 %.
void expect_usable(const svg::Scene& s, const Rig& r, const char* what) {
  SCOPED_TRACE(what);
  test::expect_valid_rig(s, r, RigOptions{});
  const RigQuality q = assess_rig(r);
  EXPECT_TRUE(q.one_skeleton_per_part()) << (q.problems.empty() ? "" : q.problems[0]);
  if (r.rig_template == "none") EXPECT_EQ(q.tree_parts, q.parts);
  EXPECT_GE(q.mean_inside, 0.95);
  EXPECT_GE(q.min_inside, 0.75);
}

// The person template: 13 named keypoints, the official 14 bones, the head, hands and feet within
// `tolerance` of where they were drawn and the inner joints (shoulders, elbows, hips, knees, which
// a silhouette shows less precisely) within `inner_tolerance` (left/right may be mirrored: a
// silhouette does not say which way the figure faces).
void expect_person(const svg::Scene& s, const std::vector<svg::Vec2>& joints, double tolerance, double inner_tolerance,
                   const char* what) {
  SCOPED_TRACE(what);
  const Rig r = rig_scene(s, RigOptions{});
  expect_usable(s, r, what);
  ASSERT_EQ(r.rig_template, "human") << (r.notes.empty() ? "" : r.notes[0]);
  ASSERT_EQ(r.keypoints.size(), 13u);
  EXPECT_EQ(r.keypoint_names, human_keypoint_names());
  EXPECT_EQ(r.bones, human_bones());
  static const int mirror[13] = {0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11};
  double e0 = 0, e1 = 0;
  for (int k = 0; k < 13; ++k) {
    e0 += svg::length(r.keypoints[k] - joints[k]);
    e1 += svg::length(r.keypoints[mirror[k]] - joints[k]);
  }
  const bool m = e1 < e0;
  for (int k = 0; k < 13; ++k) {
    const bool end = k == 0 || k == 5 || k == 6 || k == 11 || k == 12;
    EXPECT_LT(svg::length(r.keypoints[m ? mirror[k] : k] - joints[k]), end ? tolerance : inner_tolerance)
        << human_keypoint_names()[k];
  }
}

TEST(Figures, StickPersonGetsThePersonTemplate) {
  expect_person(test::stick_person_scene(), test::stick_person_joints(), 12, 20, "stick person");
}

TEST(Figures, PersonWithBentElbowsAndKneesGetsJointsAtTheBends) {
  // Hands on the hips, elbows out, knees bent outwards.
  const auto j = test::bent_person_joints();
  const svg::Scene s = test::figure_scene(j, 15, 5, 4);
  const Rig r = rig_scene(s, RigOptions{});
  expect_usable(s, r, "bent person");
  // Whatever the layout, every bend and limb end has its keypoint (within 8 px), not only the chords,
  // and the head one inside it (radius 15).
  for (int k : {3, 4, 5, 6, 9, 10, 11, 12}) EXPECT_LT(nearest(r.keypoints, j[k]), 8) << human_keypoint_names()[k];
  EXPECT_LT(nearest(r.keypoints, j[0]), 15);
  // The person template, asked for, names them.
  RigOptions o;
  o.rig_template = RigTemplate::Human;
  const Rig named = rig_scene(s, o);
  expect_usable(s, named, "bent person, --template human");
  if (named.rig_template == "human")
    for (const char* joint : {"left_elbow", "right_elbow", "left_knee", "right_knee"}) {
      const int k = index_of(named, joint);
      ASSERT_GE(k, 0);
      EXPECT_LT(nearest({j[3], j[4], j[9], j[10]}, named.keypoints[k]), 10) << joint;
    }
  else
    EXPECT_FALSE(named.warnings.empty());
}

TEST(Figures, ArmRaisedOverTheHeadIsStillAnArm) {
  const auto j = test::waving_person_joints();
  expect_person(test::figure_scene(j, 15, 5, 4), j, 14, 28, "waving person");
  const Rig r = rig_scene(test::figure_scene(j, 15, 5, 4), RigOptions{});
  // Some wrist is above the head: the raised hand has its own keypoint.
  const int lw = index_of(r, "left_wrist"), rw = index_of(r, "right_wrist"), head = index_of(r, "head");
  EXPECT_LT(std::min(r.keypoints[lw].y, r.keypoints[rw].y), r.keypoints[head].y);
}

TEST(Figures, SittingFigureFallsBackWithAReason) {
  const svg::Scene s = test::sitting_scene();
  const Rig r = rig_scene(s, RigOptions{});
  expect_usable(s, r, "sitting");
  EXPECT_EQ(r.rig_template, "none");
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("no person layout"), std::string::npos) << r.notes[0];
  // Asked for the person template, it still rigs and warns why it could not.
  RigOptions o;
  o.rig_template = RigTemplate::Human;
  const Rig forced = rig_scene(s, o);
  expect_usable(s, forced, "sitting, --template human");
  if (forced.rig_template == "none") {
    const bool warned = std::any_of(forced.warnings.begin(), forced.warnings.end(), [](const std::string& w) {
      return w.find("person template not used: ") != std::string::npos;
    });
    EXPECT_TRUE(warned);
  }
}

TEST(Figures, QuadrupedIsATreeWithAKeypointOnEveryFoot) {
  const svg::Scene s = test::animal_scene();
  const Rig r = rig_scene(s, RigOptions{});
  expect_usable(s, r, "quadruped");
  EXPECT_EQ(r.rig_template, "none");
  EXPECT_GE(r.keypoints.size(), 7u);
  EXPECT_LE(r.keypoints.size(), 20u);
  for (const svg::Vec2 foot : {svg::Vec2{75, 178}, svg::Vec2{95, 178}, svg::Vec2{160, 178}, svg::Vec2{180, 178}})
    EXPECT_LT(nearest(r.keypoints, foot), 10) << foot.x;
  EXPECT_LT(nearest(r.keypoints, {212, 92}), 14);  // head
  EXPECT_LT(nearest(r.keypoints, {34, 93}), 10);   // tail tip
}

TEST(Figures, SnakeGetsKeypointsAlongItsBends) {
  const svg::Scene s = test::snake_scene();
  const Rig r = rig_scene(s, RigOptions{});
  expect_usable(s, r, "snake");
  EXPECT_GE(r.keypoints.size(), 5u);
  // Troughs and crest of the body (y = 128 ± 40 at x ≈ 59, 128, 197) each have a keypoint near them.
  for (const svg::Vec2 bend : {svg::Vec2{58.7, 168}, svg::Vec2{128, 88}, svg::Vec2{197.3, 168}})
    EXPECT_LT(nearest(r.keypoints, bend), 12) << bend.x;
  EXPECT_EQ(r.bones.size(), r.keypoints.size() - 1);
}

TEST(Figures, TwoSeparatePartsAreTwoTrees) {
  const svg::Scene s = test::two_parts_scene();
  const Rig r = rig_scene(s, RigOptions{});
  expect_usable(s, r, "two parts");
  const RigQuality q = assess_rig(r);
  EXPECT_EQ(q.parts, 2);
  EXPECT_EQ(q.cross_bones, 0);
  // The L bends at its corner; the cross has a junction and four ends.
  EXPECT_LT(nearest(r.keypoints, {40, 200}), 10);
  for (const svg::Vec2 end : {svg::Vec2{180, 70}, svg::Vec2{180, 190}, svg::Vec2{130, 120}, svg::Vec2{230, 120}})
    EXPECT_LT(nearest(r.keypoints, end), 14) << end.x << "," << end.y;
}

TEST(Figures, RingIsOneTreeAroundTheHole) {
  const svg::Scene s = test::ring_scene();
  const Rig r = rig_scene(s, RigOptions{});
  expect_usable(s, r, "ring");
  const RigQuality q = assess_rig(r);
  EXPECT_EQ(q.parts, 1);
  EXPECT_EQ(q.tree_parts, 1);
  EXPECT_GE(r.keypoints.size(), 4u);
  for (const auto& p : r.keypoints) EXPECT_NEAR(svg::length(p - svg::Vec2{128, 128}), 65, 10);
}

TEST(Figures, TemplateNoneNeverUsesThePersonTemplate) {
  RigOptions o;
  o.rig_template = RigTemplate::None;
  const svg::Scene s = test::figure_scene(test::bent_person_joints(), 15, 5, 4);
  const Rig r = rig_scene(s, o);
  expect_usable(s, r, "bent person, --template none");
  EXPECT_EQ(r.rig_template, "none");
  EXPECT_TRUE(r.keypoint_names.empty());
  // Template-free, the person still gets its limb ends, elbows and knees.
  const auto j = test::bent_person_joints();
  for (int k : {3, 4, 5, 6, 9, 10, 11, 12}) EXPECT_LT(nearest(r.keypoints, j[k]), 12) << k;
}

TEST(Figures, GivenKeypointsAreNotTemplated) {
  const svg::Scene s = test::human_scene();
  KeypointInput kp;
  kp.keypoints = test::human_joints();
  kp.bones = test::human_bones();
  const Rig r = rig_scene(s, RigOptions{}, &kp);
  EXPECT_EQ(r.rig_template, "given");
  EXPECT_EQ(r.keypoints.size(), 13u);
  EXPECT_EQ(r.bones.size(), 14u);
}

TEST(Figures, TemplateNamesRoundTrip) {
  EXPECT_EQ(rig_template_from_name("auto"), RigTemplate::Auto);
  EXPECT_EQ(rig_template_from_name("human"), RigTemplate::Human);
  EXPECT_EQ(rig_template_from_name("none"), RigTemplate::None);
  EXPECT_EQ(rig_template_name(RigTemplate::Human), "human");
  EXPECT_THROW(rig_template_from_name("person"), Error);
}

}  // namespace
}  // namespace aniclipart::rig
