#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include "aniclipart/anim/deformer.h"
#include "aniclipart/core/error.h"
#include "anim_test_support.h"

namespace aniclipart::anim {
namespace {

TEST(Deformer, RestKeypointsGiveTheRestPoints) {
  const RiggedClipart& r = testing::dancer();
  for (const DeformMethod m : {DeformMethod::Arap, DeformMethod::Lbs}) {
    const Deformer d = make_deformer(r, m);
    const at::Tensor rest = rest_scene_points(r);
    const at::Tensor out = deform_scene_points(d, rest_keypoints(r.rig).unsqueeze(0));
    ASSERT_EQ(out.sizes(), (std::vector<int64_t>{1, rest.size(0), 2}));
    EXPECT_LT((out[0] - rest).abs().max().item<double>(), 1e-6) << deform_method_name(m);
  }
}

TEST(Deformer, TranslatingEveryKeypointTranslatesTheScene) {
  const RiggedClipart& r = testing::dancer();
  const Deformer d = make_deformer(r, DeformMethod::Arap);
  const at::Tensor kp = rest_keypoints(r.rig).unsqueeze(0) + at::tensor({7.5, -3.25}, at::kDouble);
  const at::Tensor out = deform_scene_points(d, kp);
  const at::Tensor expected = rest_scene_points(r) + at::tensor({7.5, -3.25}, at::kDouble);
  EXPECT_LT((out[0] - expected).abs().max().item<double>(), 1e-6);
}

TEST(Deformer, GradientsReachTheKeypoints) {
  const RiggedClipart& r = testing::dancer();
  const Deformer d = make_deformer(r, DeformMethod::Arap);
  at::Tensor kp = (rest_keypoints(r.rig).unsqueeze(0).repeat({2, 1, 1}) + 1.0).set_requires_grad(true);
  const at::Tensor out = deform_scene_points(d, kp);
  out.select(2, 0).sum().backward();
  ASSERT_TRUE(kp.grad().defined());
  // Every point's x moves one-for-one with a common x shift of all handles: the x-gradients sum to #P.
  EXPECT_NEAR(kp.grad()[0].select(1, 0).sum().item<double>(), static_cast<double>(out.size(1)), 1e-3 * out.size(1));
  EXPECT_TRUE(at::isfinite(kp.grad()).all().item<bool>());
}

TEST(Deformer, RejectsBadShapesAndNoneMethod) {
  const RiggedClipart& r = testing::dancer();
  EXPECT_THROW(make_deformer(r, DeformMethod::None), Error);
  const Deformer d = make_deformer(r, DeformMethod::Arap);
  EXPECT_THROW(deform_scene_points(d, at::zeros({1, 1, 2}, at::kDouble)), Error);
  EXPECT_THROW(parse_deform_method("rigid"), Error);
  EXPECT_EQ(parse_deform_method("lbs"), DeformMethod::Lbs);
}

}  // namespace
}  // namespace aniclipart::anim
