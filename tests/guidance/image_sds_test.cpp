// Image SDS (Stable Diffusion 1.x, tiny-sd): the latent gradient is g, the recipe matches a step computed
// by hand from the same draws, the frame gradient is the VJP of g through resize and VAE, determinism.
#include "aniclipart/guidance/image_sds.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/core/error.h"
#include "test_paths.h"

namespace g = aniclipart::guidance;
namespace m = aniclipart::models;

namespace {

const char* kPrompt = "a dog wagging its tail";

const m::TextToImagePipeline& tiny_pipeline() {
  static const m::TextToImagePipeline p = m::TextToImagePipeline::load(aniclipart::test::shared_path("fixtures/tiny-sd"));
  return p;
}

// Small images keep the tiny UNet fast: 64 px → 8² latents.
g::ImageSDSOptions small(int64_t size = 64) {
  g::ImageSDSOptions o;
  o.image_size = size;
  return o;
}

g::ImageSDS make_sds(const g::ImageSDSOptions& o) { return g::ImageSDS(tiny_pipeline(), kPrompt, o, "", false); }

at::Generator seeded(uint64_t seed) { return at::detail::createCPUGenerator(seed); }

at::Tensor frames(int64_t n, int64_t h, int64_t w, uint64_t seed = 1) {
  at::Generator gen = seeded(seed);
  return at::rand({n, h, w, 3}, gen).requires_grad_(true);
}

}  // namespace

TEST(ImageSDS, latent_gradient_is_g_per_frame_and_loss_is_half_its_squared_norm) {
  g::ImageSDS sds = make_sds(small());
  at::Tensor x = frames(3, 32, 32);
  g::ImageSDSTrace trace;
  const g::SDSStep s = sds.step(x, seeded(7), &trace);
  ASSERT_EQ(trace.resized.sizes(), (std::vector<int64_t>{3, 3, 64, 64}));   // resized to image_size
  ASSERT_EQ(trace.latents.sizes(), (std::vector<int64_t>{3, 4, 8, 8}));     // one latent image per frame
  s.loss.backward();
  EXPECT_TRUE(at::equal(trace.latents.grad(), trace.grad));
  const double g2 = trace.grad.to(at::kDouble).square().sum().item<double>();
  EXPECT_NEAR(s.loss.item<double>(), 0.5 * g2, 1e-6 * g2);
  EXPECT_NEAR(s.grad_norm, std::sqrt(g2), 1e-9 * std::sqrt(g2));
  EXPECT_GE(s.t, 20);
  EXPECT_LE(s.t, 980);
  ASSERT_TRUE(x.grad().defined());
  for (int64_t f = 0; f < 3; ++f) EXPECT_GT(x.grad()[f].abs().sum().item<double>(), 0.0) << f;
}

TEST(ImageSDS, recipe_matches_a_hand_computed_step) {
  g::ImageSDSOptions o = small();
  o.guidance_scale = 100;
  g::ImageSDS sds = make_sds(o);
  at::Tensor x = frames(2, 48, 48);
  g::ImageSDSTrace trace;
  const g::SDSStep s = sds.step(x, seeded(21), &trace);

  // The draws, replayed in the documented order: augmentation, posterior sample, t, noise.
  at::Generator gen = seeded(21);
  const g::AugmentParams ap = g::sample_augment(48, 48, gen, o.augment_options);
  EXPECT_EQ(ap.endpoints, trace.augment.endpoints);
  at::NoGradGuard no_grad;
  m::TextToImagePipeline p = tiny_pipeline();
  const at::Tensor aug = g::apply_augment(x.detach().permute({0, 3, 1, 2}), ap);                      // [2, 3, 48, 48]
  const at::Tensor img = at::upsample_bilinear2d(aug, {64, 64}, false);                               // [2, 3, 64, 64]
  EXPECT_TRUE(at::allclose(img, trace.resized.detach(), 1e-6, 1e-7));
  const m::LatentDistribution post = p.vae->encode(img * 2 - 1);
  const at::Tensor z = (post.mean + post.std() * at::randn(post.mean.sizes(), gen)) * 0.18215;       // [2, 4, 8, 8]
  EXPECT_TRUE(at::allclose(z, trace.latents.detach(), 1e-5, 1e-6));
  const int64_t t = at::randint(20, 981, {1}, gen).item<int64_t>();
  EXPECT_EQ(t, s.t);
  const at::Tensor eps = at::randn({2, 4, 8, 8}, gen);
  EXPECT_TRUE(at::equal(eps, trace.noise));
  const double abar = p.scheduler.alphas_cumprod()[t].item<double>();
  const at::Tensor zt = std::sqrt(abar) * trace.latents.detach() + std::sqrt(1 - abar) * eps;
  EXPECT_TRUE(at::allclose(zt, trace.noisy_latents, 1e-5, 1e-6));
  // ε̂ per frame, computed frame by frame (the batch of 2 × 2 is an implementation detail).
  const at::Tensor emb = p.encode_prompt(p.tokenize({"", kPrompt}));  // [uncond; cond]
  for (int64_t f = 0; f < 2; ++f) {
    const at::Tensor zf = trace.noisy_latents.narrow(0, f, 1);
    const at::Tensor eu = p.unet->forward(zf, at::scalar_tensor(t, at::kLong), emb.narrow(0, 0, 1));
    const at::Tensor ec = p.unet->forward(zf, at::scalar_tensor(t, at::kLong), emb.narrow(0, 1, 1));
    const at::Tensor want = (1 - abar) * (eu + 100.0 * (ec - eu) - eps.narrow(0, f, 1));
    // s = 100 multiplies the float32 rounding of batched vs single UNet calls: compare relatively.
    const double rel = (trace.grad.narrow(0, f, 1) - want).norm().item<double>() / want.norm().item<double>();
    EXPECT_LT(rel, 1e-5) << f;
  }
  EXPECT_NEAR(sds.weight(t), 1 - abar, 1e-7);
}

TEST(ImageSDS, frame_gradient_is_the_vector_jacobian_product_of_g_through_resize_and_vae) {
  g::ImageSDSOptions o = small();
  o.augment = false;
  g::ImageSDS sds = make_sds(o);
  at::Tensor x = frames(2, 128, 128);  // shrinking: the antialiased resize
  g::ImageSDSTrace trace;
  sds.step(x, seeded(31), &trace).loss.backward();
  at::Generator gen = seeded(31);
  m::TextToImagePipeline p = tiny_pipeline();
  at::Tensor x2 = x.detach().clone().requires_grad_(true);
  const at::Tensor img = g::resize_frames(x2.permute({0, 3, 1, 2}), 64);
  const m::LatentDistribution post = p.vae->encode(img * 2 - 1);
  ((post.mean + post.std() * at::randn(post.mean.sizes(), gen)) * 0.18215).backward(trace.grad);
  EXPECT_TRUE(at::allclose(x.grad(), x2.grad(), 1e-4, 1e-7)) << (x.grad() - x2.grad()).abs().max().item<double>();
}

TEST(ImageSDS, same_seed_is_bit_identical_and_guidance_one_runs_only_the_conditional_branch) {
  g::ImageSDS sds = make_sds(small());
  auto run = [&](uint64_t seed) {
    at::Tensor x = frames(2, 32, 32);
    const g::SDSStep s = sds.step(x, seeded(seed));
    s.loss.backward();
    return std::make_pair(s, x.grad());
  };
  const auto a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.first.t, b.first.t);
  EXPECT_TRUE(at::equal(a.second, b.second));
  EXPECT_FALSE(at::equal(a.second, c.second));
  g::ImageSDSOptions one = small();
  one.guidance_scale = 1;
  g::ImageSDS sds1 = make_sds(one);
  g::ImageSDSTrace trace;
  sds1.step(frames(1, 32, 32), seeded(2), &trace);
  EXPECT_FALSE(trace.eps_uncond.defined());
  EXPECT_TRUE(trace.eps_cond.defined());
}

TEST(ImageSDS, bad_options_and_frames_are_errors) {
  EXPECT_THROW(make_sds([] { auto o = small(); o.t_max = 1000; return o; }()), aniclipart::Error);
  EXPECT_THROW(make_sds([] { auto o = small(); o.t_min = 500; o.t_max = 400; return o; }()), aniclipart::Error);
  EXPECT_THROW(make_sds([] { auto o = small(); o.image_size = 60; return o; }()), aniclipart::Error);
  EXPECT_THROW(make_sds([] { auto o = small(); o.guidance_scale = -1; return o; }()), aniclipart::Error);
  g::ImageSDS sds = make_sds(small());
  EXPECT_THROW(sds.step(at::rand({2, 32, 32, 4}), seeded(1)), aniclipart::Error);
  EXPECT_THROW(sds.step(at::rand({0, 32, 32, 3}), seeded(1)), aniclipart::Error);
  EXPECT_THROW(g::ImageSDS(tiny_pipeline(), at::zeros({2, 77, 16}), small()), aniclipart::Error);
}

TEST(ImageSDS, resize_is_identity_at_size_and_bilinear_otherwise) {
  const at::Tensor x = at::rand({1, 3, 16, 16});
  EXPECT_TRUE(at::equal(g::resize_frames(x, 16), x));
  EXPECT_EQ(g::resize_frames(x, 32).sizes(), (std::vector<int64_t>{1, 3, 32, 32}));
  // A constant image stays constant both ways.
  const at::Tensor c = at::full({1, 3, 24, 24}, 0.25);
  EXPECT_TRUE(at::allclose(g::resize_frames(c, 64), at::full({1, 3, 64, 64}, 0.25), 0, 1e-6));
  EXPECT_TRUE(at::allclose(g::resize_frames(c, 8), at::full({1, 3, 8, 8}, 0.25), 0, 1e-6));
}
