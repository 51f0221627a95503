// The official example formats end to end: hand-made human, animal and layered clipart in
// tests/data/rig/ with *_keypoint.svg, *_skeleton.txt, *_layer.json and a COCO pose.
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/keypoint_files.h"
#include "aniclipart/rig/layers.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "rig/rig_checks.h"
#include "test_paths.h"

namespace aniclipart::rig {
namespace {

struct Example {
  svg::Scene scene;
  KeypointInput kp;
};

Example load(const std::string& name) {
  const svg::Scene src = svg::read_svg_file(test::data_path("rig/" + name + ".svg"));
  Example e;
  e.scene = svg::normalize(src);
  const KeypointFile kf = read_keypoint_svg_file(test::data_path("rig/" + name + "_keypoint.svg"));
  e.kp.keypoints = frame_to_canvas(kf.points, kf.view_x, kf.view_y, kf.view_width, kf.view_height, 256);
  e.kp.bones = read_skeleton_file(test::data_path("rig/" + name + "_skeleton.txt"),
                                  static_cast<int>(e.kp.keypoints.size()));
  return e;
}

TEST(OfficialFormats, HumanRigsWithItsOwnKAndB) {
  const Example e = load("man");
  ASSERT_EQ(e.kp.keypoints.size(), 13u);  // 14 circles, one commented out
  ASSERT_EQ(e.kp.bones.size(), 14u);
  // 512 frame → 256 canvas is exactly ½.
  EXPECT_DOUBLE_EQ(e.kp.keypoints[0].x, 128);
  EXPECT_DOUBLE_EQ(e.kp.keypoints[0].y, 50);
  const Rig r = rig_scene(e.scene, RigOptions{}, &e.kp);
  EXPECT_EQ(r.keypoints.size(), 13u);
  EXPECT_EQ(r.bones.size(), 14u);
  test::expect_valid_rig(e.scene, r, RigOptions{});
}

TEST(OfficialFormats, AnimalRigsWithItsOwnKAndB) {
  const Example e = load("dog");
  const Rig r = rig_scene(e.scene, RigOptions{}, &e.kp);
  EXPECT_EQ(r.keypoints.size(), 9u);
  EXPECT_EQ(r.bones.size(), 8u);
  test::expect_valid_rig(e.scene, r, RigOptions{});
}

TEST(OfficialFormats, LayeredHumanRigsEachLayer) {
  const Example e = load("man");
  const auto layers = read_layer_json_file(test::data_path("rig/man_layer.json"), static_cast<int>(e.scene.paths.size()),
                                           static_cast<int>(e.kp.keypoints.size()));
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_EQ(layers[1].paths, std::vector<int>{5});
  EXPECT_EQ(layers[1].keypoint_indices, (std::vector<int>{4, 6}));
  RigOptions o;
  o.subdivide = true;  // the official layered mode needs it
  const Rig r = rig_scene(e.scene, o, &e.kp, layers);
  ASSERT_EQ(r.layers.size(), 2u);
  EXPECT_EQ(r.keypoints.size(), 13u);
  EXPECT_EQ(r.bones.size(), 14u);
  EXPECT_EQ(r.layers[0].keypoint_indices.size(), 12u);
  EXPECT_EQ(r.layers[1].keypoint_indices, (std::vector<int>{4, 6}));
  test::expect_valid_rig(e.scene, r, o, /*same_points=*/false);
  // Paint order kept: contours follow path order, each bound in its own layer's mesh.
  for (size_t i = 0, k = 0; i < r.contours.size(); ++i) {
    const int want = r.contour_path[i] == 5 ? 1 : 0;
    for (size_t j = 0; j < r.contours[i].points.size(); ++j, ++k) EXPECT_EQ(r.bindings[k].layer, want);
    if (i > 0) EXPECT_GE(r.contour_path[i], r.contour_path[i - 1]);
  }
}

TEST(OfficialFormats, AutoLayersFromTopLevelGroups) {
  const svg::Scene s = svg::normalize(svg::read_svg_file(test::data_path("rig/man_groups.svg")));
  const auto layers = layers_from_groups(s);
  ASSERT_EQ(layers.size(), 3u);
  EXPECT_EQ(layers[0].name, "body");
  EXPECT_EQ(layers[1].name, "forearm");
  EXPECT_EQ(layers[1].paths, std::vector<int>{5});
  const Rig r = rig_scene(s, RigOptions{}, nullptr, layers);
  ASSERT_EQ(r.layers.size(), 3u);
  test::expect_valid_rig(s, r, RigOptions{});
  for (const auto& l : r.layers) EXPECT_GE(l.keypoint_indices.size(), 2u);
}

TEST(OfficialFormats, CocoPoseMergesTheFaceLikeTheOfficialTool) {
  const Pose13 p = read_coco_pose_file(test::data_path("rig/man_pose.json"));
  ASSERT_EQ(p.points.size(), 13u);
  ASSERT_EQ(p.bones.size(), 14u);
  const Example e = load("man");
  const auto pts = frame_to_canvas(p.points, 0, 0, 512, 512, 256);
  // The face point is the mean of nose, eyes and ears; the rest equal the 13-point file.
  EXPECT_NEAR(pts[0].x, 128 + 0.0, 1.0);
  for (size_t i = 1; i < 13; ++i) EXPECT_NEAR(svg::length(pts[i] - e.kp.keypoints[i]), 0, 1e-9);
  EXPECT_EQ(p.bones, e.kp.bones);
  KeypointInput kp{pts, p.bones};
  const Rig r = rig_scene(e.scene, RigOptions{}, &kp);
  test::expect_valid_rig(e.scene, r, RigOptions{});
}

TEST(OfficialFormats, ExportReadsBackTheSame) {
  const Example e = load("dog");
  const KeypointFile kf = read_keypoint_svg_string(keypoint_svg_string(e.kp.keypoints, 256, 256));
  ASSERT_EQ(kf.points.size(), e.kp.keypoints.size());
  for (size_t i = 0; i < kf.points.size(); ++i) EXPECT_NEAR(svg::length(kf.points[i] - e.kp.keypoints[i]), 0, 1e-6);
  EXPECT_EQ(read_skeleton_string(skeleton_string(e.kp.bones), 9), e.kp.bones);
}

TEST(RigJson, RoundTripKeepsEveryField) {
  const Example e = load("dog");
  const Rig r = rig_scene(e.scene, RigOptions{}, &e.kp);
  const Rig b = rig_from_json(rig_to_json(r, "<svg/>"));
  EXPECT_EQ(b.width, 256);
  EXPECT_EQ(b.bones, r.bones);
  ASSERT_EQ(b.keypoints.size(), r.keypoints.size());
  ASSERT_EQ(b.layers.size(), 1u);
  EXPECT_EQ(b.layers[0].mesh.triangles, r.layers[0].mesh.triangles);
  EXPECT_EQ(b.layers[0].keypoint_vertices, r.layers[0].keypoint_vertices);
  ASSERT_EQ(b.bindings.size(), r.bindings.size());
  for (size_t i = 0; i < b.bindings.size(); ++i) {
    EXPECT_EQ(b.bindings[i].triangle, r.bindings[i].triangle);
    EXPECT_DOUBLE_EQ(b.bindings[i].weights[1], r.bindings[i].weights[1]);
  }
  ASSERT_EQ(b.contours.size(), r.contours.size());
  EXPECT_THROW(rig_from_json("{\"canvas\": [256, 256]}"), Error);
}

// Indices that are floats or do not fit an int and a degenerate canvas are bad input naming the
// field (the fuzzer found a float index converted to int: undefined behaviour). JSON itself cannot
// carry an infinity (nlohmann refuses 1e400 as a number overflow).
TEST(RigJson, RefusesIndicesThatAreNotIntsAndABadCanvas) {
  const Example e = load("dog");
  const std::string good = rig_to_json(rig_scene(e.scene, RigOptions{}, &e.kp), "<svg/>");
  auto expect_bad = [&](const std::string& from, const std::string& to, const std::string& field) {
    test::expect_rig_json_refused(good, from, to, "rig.json", field);
  };
  expect_bad("\"bindings\":[[0,", "\"bindings\":[[4.1e116,", "bindings");
  expect_bad("\"bindings\":[[0,", "\"bindings\":[[3000000000,", "bindings");
  expect_bad("\"keypoint_vertices\":[", "\"keypoint_vertices\":[1.5,", "keypoint_vertices");
  expect_bad("\"canvas\":[256", "\"canvas\":[-256", "canvas");
  expect_bad("\"keypoints\":[[", "\"keypoints\":[[\"x\",0],[", "keypoints");
}

}  // namespace
}  // namespace aniclipart::rig
