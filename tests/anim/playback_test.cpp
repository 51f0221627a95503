#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include "aniclipart/anim/deformer.h"
#include "aniclipart/anim/playback.h"
#include "aniclipart/core/error.h"
#include "anim_test_support.h"

namespace aniclipart::anim {
namespace {

Animation still_animation(int64_t frames, int64_t loops) {
  const RiggedClipart& r = testing::dancer();
  Animation a;
  a.width = r.rig.width, a.height = r.rig.height;
  a.frames = frames, a.loop_count = loops;
  const at::Tensor kp = rest_keypoints(r.rig);
  a.trajectory = trajectory_from_tensor(at::stack({kp, kp, kp, kp}, 1));
  a.rig_json = r.rig_json;
  return a;
}

double max_point_difference(const svg::Scene& a, const svg::Scene& b) {
  double m = 0;
  for (size_t p = 0; p < a.paths.size(); ++p)
    for (size_t c = 0; c < a.paths[p].contours.size(); ++c)
      for (size_t i = 0; i < a.paths[p].contours[c].points.size(); ++i) {
        const svg::Vec2 u = a.paths[p].contours[c].points[i], v = b.paths[p].contours[c].points[i];
        m = std::max(m, std::max(std::abs(u.x - v.x), std::abs(u.y - v.y)));
      }
  return m;
}

TEST(Playback, StillTrajectoriesReproduceTheRestScene) {
  const Playback p = play(still_animation(8, 2));
  const auto scenes = frame_scenes(p);
  ASSERT_EQ(scenes.size(), 8u);
  for (const auto& s : scenes) EXPECT_LT(max_point_difference(s, testing::dancer().scene), 1e-6);
  EXPECT_EQ(frame_keypoints(p).sizes(), (std::vector<int64_t>{8, static_cast<int64_t>(testing::dancer().rig.keypoints.size()), 2}));
}

TEST(Playback, BezierEndPoseAndPingPongSchedule) {
  Animation a = still_animation(8, 1);  // Q = 4 poses at t = 0, 1/3, 2/3, 1; frames 0 1 2 3 3 2 1 0
  const at::Tensor kp = rest_keypoints(testing::dancer().rig);
  a.trajectory = trajectory_from_tensor(at::stack({kp, kp + 3.0, kp + 6.0, kp + 9.0}, 1));  // straight line: position = kp + 9 t
  const Playback p = play(a);
  const at::Tensor fk = frame_keypoints(p);
  EXPECT_NEAR((fk[3] - kp).mean().item<double>(), 9.0, 1e-9);
  EXPECT_NEAR((fk[4] - kp).mean().item<double>(), 9.0, 1e-9);
  EXPECT_NEAR((fk[1] - kp).mean().item<double>(), 3.0, 1e-9);
  EXPECT_NEAR((fk[7] - kp).mean().item<double>(), 0.0, 1e-9);
  // A pure translation of every keypoint translates the whole clipart.
  const auto scenes = frame_scenes(p);
  const svg::Vec2 moved = scenes[3].paths[0].contours[0].points[0];
  const svg::Vec2 rest = testing::dancer().scene.paths[0].contours[0].points[0];
  EXPECT_NEAR(moved.x - rest.x, 9.0, 1e-6);
  EXPECT_NEAR(moved.y - rest.y, 9.0, 1e-6);
}

TEST(Playback, PinnedStartIgnoresAMovedFirstControlPoint) {
  Animation a = still_animation(4, 0);
  at::Tensor moved = trajectory_tensor(a.trajectory);
  moved.select(1, 0).add_(5.0);
  a.trajectory = trajectory_from_tensor(moved);
  const Playback pinned = play(a);
  EXPECT_LT((frame_keypoints(pinned)[0] - rest_keypoints(testing::dancer().rig)).abs().max().item<double>(), 1e-12);
  a.pin_start = false;
  const Playback free = play(a);
  EXPECT_NEAR((frame_keypoints(free)[0] - rest_keypoints(testing::dancer().rig)).mean().item<double>(), 5.0, 1e-9);
}

TEST(Playback, RenderFramesSharesUniquePoses) {
  Animation a = still_animation(6, 1);
  const at::Tensor kp = rest_keypoints(testing::dancer().rig);
  a.trajectory = trajectory_from_tensor(at::stack({kp, kp + 4.0, kp - 4.0, kp + at::tensor({8.0, 0.0}, at::kDouble)}, 1));
  const Playback p = play(a);
  const auto frames = render_frames(p, 64, 64, a.background);
  ASSERT_EQ(frames.size(), 6u);
  EXPECT_EQ(frames[0].width, 64);
  EXPECT_EQ(frames[0].pixels.size(), 64u * 64u * 4u);
  EXPECT_EQ(frames[1].pixels, frames[4].pixels);  // ping-pong: frame 4 shows pose 1 again
  EXPECT_NE(frames[0].pixels, frames[2].pixels);
  EXPECT_EQ(frames[0].pixels[3], 255);  // white background is opaque
  const auto clear = render_frames(p, 64, 64, std::nullopt);
  EXPECT_EQ(clear[0].pixels[3], 0);  // the corner is outside the clipart
  EXPECT_THROW(render_frames(p, 0, 64, std::nullopt), Error);
}

TEST(Playback, PointsKindNeedsNoMesh) {
  Animation a = still_animation(4, 0);
  a.deformation = DeformMethod::None;
  a.kind = TrajectoryKind::Points;
  const at::Tensor rest = rest_scene_points(testing::dancer());
  a.trajectory = trajectory_from_tensor(at::stack({rest, rest + 1.0, rest + 2.0, rest + 3.0}, 0));
  const Playback p = play(a);
  const auto scenes = frame_scenes(p);
  ASSERT_EQ(scenes.size(), 4u);
  EXPECT_NEAR(scenes[2].paths[0].contours[0].points[0].x - testing::dancer().scene.paths[0].contours[0].points[0].x,
              2.0, 1e-12);
  EXPECT_FALSE(frame_keypoints(p).defined());
}

TEST(Playback, BitmapRigsRenderByTextureWarpAndRefuseVectorScenes) {
  const RiggedClipart& r = testing::bitmap_dancer();
  Animation a;
  a.width = r.rig.width, a.height = r.rig.height;
  a.frames = 4, a.loop_count = 1;
  a.background.reset();
  const at::Tensor kp = rest_keypoints(r.rig);
  a.trajectory = trajectory_from_tensor(at::stack({kp, kp, kp + 5.0, kp + 10.0}, 1));
  a.rig_json = r.rig_json;
  const Playback p = play(a);
  const auto frames = render_frames(p, 256, 256, std::nullopt);
  ASSERT_EQ(frames.size(), 4u);
  // Frame 0 is the rest pose: the texture warp gives the image back (bilinear at texel centres).
  const imageio::ImageRgba8& src = testing::dancer_image();
  // Compared premultiplied (straight colour means nothing where alpha rounds to 0).
  double diff = 0, worst = 0;
  for (size_t i = 0; i < src.pixels.size(); ++i) {
    const size_t a = i - i % 4 + 3;
    const double s = i % 4 == 3 ? src.pixels[i] : src.pixels[i] * src.pixels[a] / 255.0;
    const double o = i % 4 == 3 ? frames[0].pixels[i] : frames[0].pixels[i] * frames[0].pixels[a] / 255.0;
    diff += std::abs(s - o), worst = std::max(worst, std::abs(s - o));
  }
  EXPECT_LT(diff / src.pixels.size(), 0.05) << "mean abs difference in 1/255";
  EXPECT_LE(worst, 1.0) << "max abs difference in 1/255 (8-bit rounding of straight colour)";
  EXPECT_NE(frames[0].pixels, frames[1].pixels);  // pose 1 has moved
  EXPECT_THROW(frame_scenes(p), Error);
}

}  // namespace
}  // namespace aniclipart::anim
