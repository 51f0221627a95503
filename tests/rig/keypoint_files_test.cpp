// Keypoint, skeleton, layer and pose file parsing, including malformed input.
#include "aniclipart/rig/keypoint_files.h"

#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/layers.h"

namespace aniclipart::rig {
namespace {

int code(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.exit_code();
  }
  return 0;
}

TEST(ReadKeypointSvg, CircleCentresInDocumentOrderSkippingComments) {
  const KeypointFile k = read_keypoint_svg_string(
      "<svg viewBox='0 0 512 400'><circle cx='1' cy='2' r='3'/><!-- <circle cx='9' cy='9'/> -->"
      "<g><circle cx='4.5' cy='6'/></g><circle cx='7' cy='8px'/></svg>");
  ASSERT_EQ(k.points.size(), 3u);
  EXPECT_EQ(k.points[1].x, 4.5);
  EXPECT_EQ(k.points[2].y, 8);
  EXPECT_EQ(k.view_width, 512);
  EXPECT_EQ(k.view_height, 400);
}

TEST(ReadKeypointSvg, MalformedFilesAreBadInput) {
  EXPECT_EQ(code([] { read_keypoint_svg_string("<svg><circle cx='a' cy='1'/></svg>", "k.svg"); }), 2);
  EXPECT_EQ(code([] { read_keypoint_svg_string("<svg></svg>", "k.svg"); }), 2);
  EXPECT_EQ(code([] { read_keypoint_svg_string("<svg><circle", "k.svg"); }), 2);
  EXPECT_EQ(code([] { read_keypoint_svg_string("<svg><g transform='scale(2)'><circle cx='1' cy='1'/></g></svg>"); }), 2);
  EXPECT_EQ(code([] { read_keypoint_svg_file("/nonexistent/k.svg"); }), 2);
}

TEST(FrameToCanvas, MatchesNormalizeScaling) {
  const auto p = frame_to_canvas({{0, 0}, {512, 256}}, 0, 0, 512, 256, 256);
  EXPECT_DOUBLE_EQ(p[0].x, 0);
  EXPECT_DOUBLE_EQ(p[0].y, 64);  // a 512×256 frame is centred vertically
  EXPECT_DOUBLE_EQ(p[1].x, 256);
  EXPECT_DOUBLE_EQ(p[1].y, 192);
}

TEST(ReadSkeleton, PairsDuplicatesAndErrors) {
  const auto b = read_skeleton_string("0 1\n\n1 2\r\n2 1\n# comment\n", 3);
  EXPECT_EQ(b, (std::vector<std::array<int, 2>>{{0, 1}, {1, 2}}));
  EXPECT_EQ(code([] { read_skeleton_string("0 3\n", 3, "s.txt"); }), 2);
  EXPECT_EQ(code([] { read_skeleton_string("1 1\n", 3, "s.txt"); }), 2);
  EXPECT_EQ(code([] { read_skeleton_string("0 1 2\n", 3, "s.txt"); }), 2);
  EXPECT_EQ(code([] { read_skeleton_string("0 x\n", 3, "s.txt"); }), 2);
  EXPECT_EQ(code([] { read_skeleton_string("-1 0\n", 3, "s.txt"); }), 2);
}

TEST(ReadCocoPose, LayoutsAndBestScore) {
  std::string flat = "[";
  for (int i = 0; i < 17; ++i) flat += std::to_string(i * 10) + "," + std::to_string(i) + ",1" + (i < 16 ? "," : "]");
  const Pose13 a = read_coco_pose_string(flat);
  ASSERT_EQ(a.points.size(), 13u);
  EXPECT_DOUBLE_EQ(a.points[0].x, 20);  // mean of 0, 10, 20, 30, 40
  EXPECT_DOUBLE_EQ(a.points[1].x, 50);  // left shoulder, COCO 5
  const Pose13 b = read_coco_pose_string("{\"instance_info\": [{\"keypoints\": [" + std::string(
      "[0,0],[1,0],[2,0],[3,0],[4,0],[5,0],[6,0],[7,0],[8,0],[9,0],[10,0],[11,0],[12,0],[13,0],[14,0],[15,0],[16,0]") +
      "], \"score\": 1}]}");
  EXPECT_DOUBLE_EQ(b.points[12].x, 16);
  EXPECT_EQ(b.bones.size(), 14u);
  EXPECT_EQ(code([] { read_coco_pose_string("{\"keypoints\": [1, 2, 3]}", "p.json"); }), 2);
  EXPECT_EQ(code([] { read_coco_pose_string("not json", "p.json"); }), 2);
}

TEST(ReadLayerJson, OneBasedIndicesAndPartition) {
  const auto l = read_layer_json_string(
      R"([{"layer":"a","path_index":[2,1],"control_index":[1,3]},{"layer":"b","path_index":[3],"control_index":[2]}])", 3, 3);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].paths, (std::vector<int>{0, 1}));
  EXPECT_EQ(l[0].keypoint_indices, (std::vector<int>{0, 2}));
  const auto back = read_layer_json_string(layer_json_string(l), 3, 3);
  EXPECT_EQ(back[1].paths, l[1].paths);
  // Missing path, doubled path, out-of-range path / keypoint, zero index.
  EXPECT_EQ(code([] { read_layer_json_string(R"([{"path_index":[1]}])", 2, -1, "l.json"); }), 2);
  EXPECT_EQ(code([] { read_layer_json_string(R"([{"path_index":[1,2]},{"path_index":[2]}])", 2, -1); }), 2);
  EXPECT_EQ(code([] { read_layer_json_string(R"([{"path_index":[1,3]}])", 2, -1); }), 2);
  EXPECT_EQ(code([] { read_layer_json_string(R"([{"path_index":[1,2],"control_index":[4]}])", 2, 3); }), 2);
  EXPECT_EQ(code([] { read_layer_json_string(R"([{"path_index":[0,1,2]}])", 2, -1); }), 2);
  EXPECT_EQ(code([] { read_layer_json_string("{}", 2, -1); }), 2);
}

}  // namespace
}  // namespace aniclipart::rig
