#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/motion/trajectories.h"

namespace aniclipart::motion {
namespace {

at::Tensor some_keypoints() {
  return at::tensor({20.0, 30.0, 128.0, 64.0, 251.0, 3.0}, at::kDouble).reshape({3, 2});
}

TEST(InitTrajectories, RandomWalkStepsWithinRadiusAndClipped) {
  TrajectoryInit init;
  init.order = 4;
  init.radius = 2.0;
  const BezierTrajectories t = init_trajectories(some_keypoints(), 256, 256, init);
  ASSERT_EQ(t.control_points.sizes(), (at::IntArrayRef{3, 5, 2}));
  EXPECT_TRUE(t.control_points.requires_grad());
  EXPECT_TRUE(t.control_points.is_leaf());
  at::Tensor cp = t.control_points.detach();
  // Inside the 5-px margin.
  EXPECT_GE(cp.min().item<double>(), 5.0);
  EXPECT_LE(cp.max().item<double>(), 251.0);
  // For the unclipped keypoints, p0 is the keypoint and every step is at most radius/2 per axis.
  EXPECT_TRUE(at::allclose(cp.select(1, 0).slice(0, 0, 2), some_keypoints().slice(0, 0, 2)));
  at::Tensor steps = (cp.slice(1, 1) - cp.slice(1, 0, -1)).slice(0, 0, 2).abs();
  EXPECT_LE(steps.max().item<double>(), 1.0 + 1e-12);
  EXPECT_GT(steps.max().item<double>(), 0.0);
  // Deterministic given the seed; another seed differs.
  EXPECT_TRUE(at::equal(cp, init_trajectories(some_keypoints(), 256, 256, init).control_points.detach()));
  init.seed = 1;
  EXPECT_FALSE(at::equal(cp, init_trajectories(some_keypoints(), 256, 256, init).control_points.detach()));
}

TEST(SampleTrajectories, PinnedStartIsTheKeypointAndGetsNoGradient) {
  TrajectoryInit init;
  init.radius = 8.0;
  init.margin = -1;
  BezierTrajectories t = init_trajectories(some_keypoints(), 256, 256, init);
  {
    at::NoGradGuard g;
    t.control_points.select(1, 0).add_(3.0);  // move p0 away: pinning must override it
  }
  at::Tensor times = at::linspace(0, 1, 6, at::kDouble);
  at::Tensor pos = sample_trajectories(t, times);
  ASSERT_EQ(pos.sizes(), (at::IntArrayRef{6, 3, 2}));
  EXPECT_TRUE(at::allclose(pos[0], some_keypoints(), 0, 1e-12));
  pos.sum().backward();
  EXPECT_EQ(t.control_points.grad().select(1, 0).abs().max().item<double>(), 0.0);
  EXPECT_GT(t.control_points.grad().select(1, 3).abs().min().item<double>(), 0.0);
  // Unpinned: p0 is the (moved) first control point and gets gradient.
  t.pin_start = false;
  t.control_points.mutable_grad().zero_();
  at::Tensor free_pos = sample_trajectories(t, times);
  EXPECT_FALSE(at::allclose(free_pos[0], some_keypoints()));
  free_pos.sum().backward();
  EXPECT_GT(t.control_points.grad().select(1, 0).abs().min().item<double>(), 0.0);
  // reset_start_points_ puts p0 back on the keypoint.
  reset_start_points_(t);
  EXPECT_TRUE(at::allclose(t.control_points.detach().select(1, 0), some_keypoints()));
}

TEST(PerFramePositions, OffsetsMoveKeypointsAndFirstPoseIsPinned) {
  PerFramePoses p = init_per_frame(some_keypoints(), 4);
  {
    at::NoGradGuard g;
    p.offsets.add_(at::arange(24, at::kDouble).reshape({4, 3, 2}));
  }
  at::Tensor pos = per_frame_positions(p);
  ASSERT_EQ(pos.sizes(), (at::IntArrayRef{4, 3, 2}));
  EXPECT_TRUE(at::allclose(pos[0], some_keypoints()));
  EXPECT_TRUE(at::allclose(pos[2], some_keypoints() + p.offsets.detach()[2]));
  pos.sum().backward();
  EXPECT_EQ(p.offsets.grad()[0].abs().max().item<double>(), 0.0);
  EXPECT_EQ(p.offsets.grad()[3].min().item<double>(), 1.0);
}

TEST(InitTrajectories, RejectsBadInput) {
  EXPECT_THROW(init_trajectories(at::zeros({3}, at::kDouble), 256, 256), Error);
  at::Tensor nan_kp = some_keypoints();
  nan_kp[1][1] = std::nan("");
  EXPECT_THROW(init_trajectories(nan_kp, 256, 256), Error);
  TrajectoryInit init;
  init.order = 0;
  EXPECT_THROW(init_trajectories(some_keypoints(), 256, 256, init), Error);
  EXPECT_THROW(init_trajectories(some_keypoints(), 0, 256), Error);
}

}  // namespace
}  // namespace aniclipart::motion
