#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/motion/schedule_tensors.h"

namespace aniclipart::motion {
namespace {

using V = std::vector<int64_t>;

TEST(LoopSchedule, LoopCountZeroIsOnePosePerFrame) {
  const LoopSchedule s = loop_schedule(5, 0);
  EXPECT_EQ(s.num_poses, 5);
  EXPECT_EQ(s.frame_pose, (V{0, 1, 2, 3, 4}));
  EXPECT_EQ(s.pose_times, (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(official_loop_frames(5, 0), s.frame_pose);
}

TEST(LoopSchedule, LoopCountOneIsOnePingPong) {
  const LoopSchedule s = loop_schedule(6, 1);
  EXPECT_EQ(s.num_poses, 3);
  EXPECT_EQ(s.frame_pose, (V{0, 1, 2, 2, 1, 0}));
  EXPECT_EQ(official_loop_frames(6, 1), s.frame_pose);
}

TEST(LoopSchedule, LoopCountTwoMatchesOfficialScript) {
  // The official scripts: N = 24, loop_num = 2, Q = 6, t = 0, .2, …, 1.
  const LoopSchedule s = loop_schedule(24, 2);
  EXPECT_EQ(s.num_poses, 6);
  EXPECT_EQ(s.frame_pose, (V{0, 1, 2, 3, 4, 5, 5, 4, 3, 2, 1, 0, 0, 1, 2, 3, 4, 5, 5, 4, 3, 2, 1, 0}));
  EXPECT_EQ(official_loop_frames(24, 2), s.frame_pose);
  EXPECT_NEAR(s.pose_times[1], 0.2, 1e-15);
  EXPECT_EQ(loop_schedule(8, 2).frame_pose, (V{0, 1, 1, 0, 0, 1, 1, 0}));
}

TEST(LoopSchedule, LoopCountThreeGivesThreeLoopsUnlikeOfficial) {
  const LoopSchedule s = loop_schedule(24, 3);
  EXPECT_EQ(s.num_poses, 4);
  EXPECT_EQ(s.frame_pose, (V{0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0}));
  // The official code makes only two loops: 16 frames instead of 24.
  EXPECT_EQ(official_loop_frames(24, 3), (V{0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0}));
  EXPECT_EQ(loop_schedule(12, 3).frame_pose, (V{0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0}));
}

TEST(LoopSchedule, RemainderFramesHoldTheRestPose) {
  const LoopSchedule s = loop_schedule(10, 2);
  EXPECT_EQ(s.num_poses, 2);
  EXPECT_EQ(s.frame_pose, (V{0, 1, 1, 0, 0, 1, 1, 0, 0, 0}));
  EXPECT_EQ(official_loop_frames(10, 2).size(), 8u);
}

TEST(ExpandToFrames, RepeatsPosesAndAccumulatesGradients) {
  const LoopSchedule s = loop_schedule(6, 1);
  at::Tensor poses = at::arange(6, at::kDouble).reshape({3, 2}).set_requires_grad(true);
  at::Tensor frames = expand_to_frames(poses, s);
  ASSERT_EQ(frames.sizes(), (at::IntArrayRef{6, 2}));
  EXPECT_EQ(frames[3][1].item<double>(), 5.0);
  frames.sum().backward();
  EXPECT_TRUE(at::equal(poses.grad(), at::full({3, 2}, 2.0, at::kDouble)));
  EXPECT_THROW(expand_to_frames(at::zeros({4, 2}, at::kDouble), s), Error);
}

TEST(LoopSchedule, RejectsImpossibleRequests) {
  EXPECT_THROW(loop_schedule(0, 0), Error);
  EXPECT_THROW(loop_schedule(5, -1), Error);
  EXPECT_THROW(loop_schedule(5, 3), Error);
}

}  // namespace
}  // namespace aniclipart::motion
