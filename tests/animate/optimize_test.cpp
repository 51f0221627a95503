// The optimisation loop with a stand-in image loss: gradients reach the trajectory parameters, every
// variant runs, seeds are bit-reproducible, checkpoints resume exactly.
#include "aniclipart/animate/optimize.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <limits>

#include "aniclipart/anim/animation_tensors.h"
#include "aniclipart/core/error.h"
#include "animate/animate_fixtures.h"

using namespace aniclipart;
using namespace aniclipart::animate;
using aniclipart::animate::test::image_guidance;
using aniclipart::animate::test::rigged_dog;
using aniclipart::animate::test::small_options;

namespace {

const anim::RiggedClipart& dog() {
  static const anim::RiggedClipart r = rigged_dog();
  return r;
}

bool all_finite_nonzero(const std::vector<at::Tensor>& params) {
  double total = 0;
  for (const auto& p : params) {
    if (!p.grad().defined() || !p.grad().isfinite().all().item<bool>()) return false;
    total += p.grad().abs().sum().item<double>();
  }
  return total > 0;
}

std::string scratch(const std::string& name) {
  const auto d = std::filesystem::path(aniclipart::test::temp_dir()) / ("animate_optimize_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace

TEST(make_problem, schedulePosesAndLayout) {
  AnimateOptions o = small_options();
  o.frames = 8;
  o.loop_count = 2;
  const AnimateProblem p = make_problem(dog(), o);
  EXPECT_EQ(p.schedule.num_poses, 2);
  EXPECT_EQ(p.pose_times.size(0), 2);
  EXPECT_EQ(p.rest_keypoints.size(0), 9);
  EXPECT_EQ(p.bones.size(), 8u);
  EXPECT_EQ(p.layout.width, 32);
  EXPECT_DOUBLE_EQ(p.scale_x, 32.0 / 256.0);
}

TEST(render_poses, restPoseIsTheClipartOnWhite) {
  const AnimateProblem p = make_problem(dog(), small_options());
  const at::Tensor img = render_poses(p, p.rest_points.unsqueeze(0));
  ASSERT_EQ(img.sizes(), (std::vector<int64_t>{1, 32, 32, 3}));
  EXPECT_NEAR(img[0][0][0][0].item<double>(), 1.0, 1e-6);    // corner: white background
  EXPECT_LT(img[0][16][16].mean().item<double>(), 0.7);       // body: brown
  EXPECT_GE(img.min().item<double>(), -1e-6);
}

TEST(AnimationOptimizer, gradientsReachTheTrajectoryParameters) {
  const AnimateOptions o = small_options();
  const AnimateProblem p = make_problem(dog(), o);
  AnimationOptimizer opt(p, o);
  const at::Tensor before = opt.current_pose_keypoints();
  const StepReport r = opt.step(image_guidance);
  EXPECT_TRUE(std::isfinite(r.loss));
  EXPECT_GT(r.guidance, 0);
  EXPECT_EQ(r.t, 7);
  EXPECT_GT(r.param_grad_norm, 0);
  EXPECT_TRUE(all_finite_nonzero(opt.parameters()));
  EXPECT_NEAR(r.lr, 0.005 * 0.1, 1e-12);  // the schedule's step-0 factor with the MLP's base lr
  const at::Tensor after = opt.current_pose_keypoints();
  EXPECT_FALSE(after.equal(before));
  // Pinned start: pose 0 (t = 0) stays the rest pose.
  EXPECT_TRUE(after[0].allclose(p.rest_keypoints, 0, 1e-9));
}

TEST(AnimationOptimizer, everyVariantTakesAStep) {
  struct V {
    const char* name;
    std::function<void(AnimateOptions&)> set;
  };
  const std::vector<V> variants{
      {"no-mlp", [](AnimateOptions& o) { o.mlp = false; }},
      {"lbs", [](AnimateOptions& o) { o.deformation = "lbs"; }},
      {"none", [](AnimateOptions& o) { o.deformation = "none"; }},
      {"per-frame", [](AnimateOptions& o) { o.trajectory = TrajectoryMode::PerFrame; }},
      {"quadratic", [](AnimateOptions& o) { o.order = 2; }},
      {"no-skeleton", [](AnimateOptions& o) { o.skeleton = false; }},
      {"no-loop", [](AnimateOptions& o) { o.loop_count = 0; }},
  };
  for (const auto& v : variants) {
    AnimateOptions o = small_options();
    v.set(o);
    const AnimateProblem p = make_problem(dog(), o);
    AnimationOptimizer opt(p, o);
    const StepReport r = opt.step(image_guidance);
    EXPECT_TRUE(std::isfinite(r.loss)) << v.name;
    EXPECT_TRUE(all_finite_nonzero(opt.parameters())) << v.name;
    const anim::Animation a = opt.animation("{}");
    EXPECT_NO_THROW(anim::validate_animation(a)) << v.name;
  }
}

TEST(AnimationOptimizer, layeredRigTakesAStep) {
  const anim::RiggedClipart man = aniclipart::animate::test::rigged_layered_man();
  ASSERT_EQ(man.rig.layers.size(), 2u);
  const AnimateOptions o = small_options();
  const AnimateProblem p = make_problem(man, o);
  AnimationOptimizer opt(p, o);
  const StepReport r = opt.step(image_guidance);
  EXPECT_TRUE(std::isfinite(r.loss));
  EXPECT_TRUE(all_finite_nonzero(opt.parameters()));
  EXPECT_EQ(opt.current_scene_points().size(1), p.layout.point_count);
}

TEST(AnimationOptimizer, withoutTheMlpThePinnedStartNeverMoves) {
  AnimateOptions o = small_options();
  o.mlp = false;
  const AnimateProblem p = make_problem(dog(), o);
  AnimationOptimizer opt(p, o);
  for (int i = 0; i < 2; ++i) opt.step(image_guidance);
  const anim::Animation a = opt.animation("{}");
  EXPECT_TRUE(anim::trajectory_tensor(a.trajectory).select(1, 0).equal(p.rest_keypoints));
  EXPECT_FALSE(anim::trajectory_tensor(a.trajectory).select(1, 3).allclose(p.rest_keypoints, 0, 1e-3));
}

TEST(AnimationOptimizer, sameSeedIsBitIdenticalOtherSeedDiffers) {
  const AnimateOptions o = small_options();
  const AnimateProblem p = make_problem(dog(), o);
  AnimationOptimizer a(p, o), b(p, o);
  for (int i = 0; i < 2; ++i) {
    a.step(image_guidance);
    b.step(image_guidance);
  }
  EXPECT_EQ(a.animation("{}").trajectory.values, b.animation("{}").trajectory.values);
  AnimateOptions o2 = o;
  o2.seed = 1001;
  AnimationOptimizer c(p, o2);
  for (int i = 0; i < 2; ++i) c.step(image_guidance);
  EXPECT_NE(a.animation("{}").trajectory.values, c.animation("{}").trajectory.values);
}

TEST(AnimationOptimizer, checkpointResumesExactly) {
  const AnimateOptions o = small_options();
  const AnimateProblem p = make_problem(dog(), o);
  AnimationOptimizer full(p, o);
  for (int i = 0; i < 3; ++i) full.step(image_guidance);
  const std::string dir = scratch("checkpoint");
  {
    AnimationOptimizer first(p, o);
    first.step(image_guidance);
    first.step(image_guidance);
    first.save_checkpoint(dir);
  }
  AnimationOptimizer second(p, o);
  second.load_checkpoint(dir);
  EXPECT_EQ(second.next_step(), 2);
  second.step(image_guidance);
  EXPECT_EQ(second.animation("{}").trajectory.values, full.animation("{}").trajectory.values);
  EXPECT_EQ(anim::animation_to_json(second.animation("{}")), anim::animation_to_json(full.animation("{}")));
}

TEST(AnimationOptimizer, checkpointOfAnotherConfigurationIsRefused) {
  const AnimateOptions o = small_options();
  const AnimateProblem p = make_problem(dog(), o);
  const std::string dir = scratch("mismatch");
  AnimationOptimizer a(p, o);
  a.step(image_guidance);
  a.save_checkpoint(dir);
  AnimateOptions o2 = o;
  o2.seed = 5;
  AnimationOptimizer b(p, o2);
  EXPECT_THROW(b.load_checkpoint(dir), Error);
}

TEST(AnimationOptimizer, nonFiniteLossIsAnError) {
  const AnimateOptions o = small_options();
  const AnimateProblem p = make_problem(dog(), o);
  AnimationOptimizer opt(p, o);
  const GuidanceFn nan_loss = [](const at::Tensor& f, at::Generator) {
    GuidanceTerms t;
    t.loss = f.sum() * std::numeric_limits<float>::quiet_NaN();
    return t;
  };
  EXPECT_THROW(opt.step(nan_loss), Error);
}

TEST(step_seed, distinctPerStepAndSeed) {
  EXPECT_NE(step_seed(1000, 0), step_seed(1000, 1));
  EXPECT_NE(step_seed(1000, 0), step_seed(1001, 0));
  EXPECT_EQ(step_seed(1000, 7), step_seed(1000, 7));
}
