// Baking (plain arrays, the Eigen deformers: what export uses) against the differentiable tensor
// deformer and the tensor texture warp: the same points and the same frames.
#include "aniclipart/anim/baked.h"

#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include "aniclipart/anim/animation_tensors.h"
#include "aniclipart/anim/deformer.h"
#include "aniclipart/core/error.h"
#include "aniclipart/motion/bezier.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/rig/bitmap.h"
#include "anim_test_support.h"

namespace aniclipart::anim {
namespace {

// A cubic Bézier animation of `rigged` whose keypoints wave with different phases.
Animation wave_animation(const RiggedClipart& r, DeformMethod method) {
  Animation a;
  a.width = r.rig.width, a.height = r.rig.height;
  a.frames = 8, a.loop_count = 1;
  a.deformation = method;
  const at::Tensor kp = rest_keypoints(r.rig);
  const at::Tensor phase = at::arange(kp.size(0), at::kDouble).unsqueeze(1);
  const at::Tensor swing = at::cat({(phase * 0.9).sin() * 9, (phase * 1.7).cos() * 6}, 1);
  a.trajectory = trajectory_from_tensor(at::stack({kp, kp + swing, kp - swing * 0.5, kp + swing * 1.5}, 1));
  a.rig_json = r.rig_json;
  return a;
}

at::Tensor as_tensor(const std::vector<PointList>& lists) {
  std::vector<double> v;
  for (const auto& l : lists)
    for (const auto& p : l) v.push_back(p.x), v.push_back(p.y);
  return at::tensor(v, at::kDouble).reshape({static_cast<int64_t>(lists.size()), -1, 2});
}

TEST(Bake, MatchesTheDifferentiableDeformer) {
  const RiggedClipart& r = testing::dancer();
  for (const DeformMethod m : {DeformMethod::Arap, DeformMethod::Lbs}) {
    const Animation a = wave_animation(r, m);
    const BakedAnimation b = bake(a);
    const Deformer d = make_deformer(r, m, a.handle_weight);
    const at::Tensor kp = as_tensor(b.keypoints_per_pose);
    ASSERT_EQ(kp.size(0), b.schedule.num_poses);
    // Keypoints: the Bézier curves sampled by the tensor code.
    const at::Tensor control = trajectory_tensor(a.trajectory);
    control.select(1, 0).copy_(rest_keypoints(r.rig));
    const at::Tensor expected_kp = motion::sample_bezier(control, at::tensor(b.schedule.pose_times, at::kDouble));
    EXPECT_LT((kp - expected_kp).abs().max().item<double>(), 1e-12) << deform_method_name(m);
    // Meshes and bound points: the tensor deformer on the same keypoints.
    const std::vector<at::Tensor> layers = deform_layers(d, expected_kp);
    ASSERT_EQ(layers.size(), b.layer_vertices_per_pose.size());
    for (size_t l = 0; l < layers.size(); ++l)
      EXPECT_LT((as_tensor(b.layer_vertices_per_pose[l]) - layers[l]).abs().max().item<double>(), 1e-7)
          << deform_method_name(m) << " layer " << l;
    const at::Tensor points = layer_vertices_to_scene_points(d, layers);
    EXPECT_LT((as_tensor(b.points_per_pose) - points).abs().max().item<double>(), 1e-7) << deform_method_name(m);
    // The poses moved (a test that cannot pass with the rest pose everywhere).
    EXPECT_GT((points[2] - rest_scene_points(r)).abs().max().item<double>(), 1.0);
  }
}

TEST(Bake, BitmapFramesMatchTheTensorTextureWarp) {
  const RiggedClipart& r = testing::bitmap_dancer();
  Animation a = wave_animation(r, DeformMethod::Arap);
  a.background = svg::Rgba{0.2f, 0.4f, 0.9f, 1.f};
  const BakedAnimation b = bake(a);
  const std::vector<imageio::ImageRgba8> frames = render_frames(b, 256, 256, a.background);
  ASSERT_EQ(frames.size(), 8u);
  for (size_t q = 0; q < b.layer_vertices_per_pose[0].size(); ++q) {
    at::Tensor v = as_tensor({b.layer_vertices_per_pose[0][q]}).to(at::kFloat);
    at::Tensor warped = rig::render_bitmap_frames(r.rig, v, 1.0)[0];  // [256, 256, 4] premultiplied
    const at::Tensor bg = at::tensor({0.2f * 1.f, 0.4f, 0.9f, 1.f}, at::kFloat);
    warped = warped + bg * (1 - warped.narrow(2, 3, 1));
    const at::Tensor expected = raster::to_straight_rgba8(warped).contiguous();
    const int64_t f = std::find(b.schedule.frame_pose.begin(), b.schedule.frame_pose.end(), static_cast<int64_t>(q)) -
                      b.schedule.frame_pose.begin();
    const std::vector<uint8_t> want(expected.data_ptr<uint8_t>(), expected.data_ptr<uint8_t>() + expected.numel());
    EXPECT_EQ(frames.at(static_cast<size_t>(f)).pixels, want) << "pose " << q;
  }
  EXPECT_NE(frames[0].pixels, frames[2].pixels);
}

TEST(Bake, ErrorsNameTheFile) {
  Animation a = wave_animation(testing::dancer(), DeformMethod::Arap);
  a.trajectory.shape[0] -= 1;  // values no longer fill the shape
  try {
    bake(a, "broken.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aniclipart::anim
