// Skeleton loss: a hand-computed example, zero at rest, gradients, bad bones.
#include "aniclipart/animate/skeleton_loss.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"

using namespace aniclipart::animate;

TEST(skeleton_loss, handComputedExample) {
  // Rest: (0,0), (3,0), (3,4): bones 0-1 (length 3) and 1-2 (length 4).
  const at::Tensor rest = at::tensor({0.0, 0.0, 3.0, 0.0, 3.0, 4.0}, at::kDouble).reshape({3, 2});
  // Pose 0: rest (loss 0). Pose 1: bone 0-1 has length 5 (error 2), bone 1-2 length 4 (error 0):
  // mean = (4 + 0) / 2 = 2. Pose 2: bone 0-1 length 3, bone 1-2 length 1 (error −3): mean = 4.5.
  const at::Tensor poses = at::stack({rest, at::tensor({0.0, 0.0, 5.0, 0.0, 5.0, 4.0}, at::kDouble).reshape({3, 2}),
                                      at::tensor({0.0, 0.0, 0.0, 3.0, 1.0, 3.0}, at::kDouble).reshape({3, 2})});
  const at::Tensor l = skeleton_loss(poses, rest, {{0, 1}, {1, 2}});
  EXPECT_NEAR(l.item<double>(), 2.0 + 4.5, 1e-12);
}

TEST(skeleton_loss, zeroAtRestAndDifferentiable) {
  const at::Tensor rest = at::tensor({0.0, 0.0, 3.0, 0.0}, at::kDouble).reshape({2, 2});
  EXPECT_EQ(skeleton_loss(rest.unsqueeze(0), rest, {{0, 1}}).item<double>(), 0.0);
  at::Tensor p = (rest * 2).unsqueeze(0).set_requires_grad(true);  // length 6 vs 3: L = 9, dL/dx1 = 2·3 = 6
  skeleton_loss(p, rest, {{0, 1}}).backward();
  EXPECT_NEAR(p.grad()[0][1][0].item<double>(), 6.0, 1e-12);
  EXPECT_NEAR(p.grad()[0][0][0].item<double>(), -6.0, 1e-12);
}

TEST(skeleton_loss, zeroLengthBoneHasFiniteGradient) {
  const at::Tensor rest = at::tensor({0.0, 0.0, 1.0, 0.0}, at::kDouble).reshape({2, 2});
  at::Tensor p = at::zeros({1, 2, 2}, at::kDouble).set_requires_grad(true);
  const at::Tensor l = skeleton_loss(p, rest, {{0, 1}});
  EXPECT_NEAR(l.item<double>(), 1.0, 1e-12);
  l.backward();
  EXPECT_TRUE(p.grad().isfinite().all().item<bool>());
}

TEST(skeleton_loss, noBonesAndBadBones) {
  const at::Tensor rest = at::zeros({2, 2}, at::kDouble);
  EXPECT_EQ(skeleton_loss(rest.unsqueeze(0), rest, {}).item<double>(), 0.0);
  EXPECT_THROW(skeleton_loss(rest.unsqueeze(0), rest, {{0, 2}}), aniclipart::Error);
  EXPECT_THROW(skeleton_loss(rest, rest, {{0, 1}}), aniclipart::Error);
}
