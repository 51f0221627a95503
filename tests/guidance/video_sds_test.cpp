#include "aniclipart/guidance/video_sds.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>

#include "aniclipart/core/error.h"
#include "test_paths.h"

namespace g = aniclipart::guidance;
namespace m = aniclipart::models;

namespace {

const char* kPrompt = "a woman dancing";

// The tiny pipeline, loaded once (each VideoSDS shares its modules).
const m::TextToVideoPipeline& tiny_pipeline() {
  static const m::TextToVideoPipeline p = m::TextToVideoPipeline::load(aniclipart::test::shared_path("fixtures/tiny-t2v"));
  return p;
}

g::VideoSDS make_sds(const g::SDSOptions& o, const std::string& negative = "") {
  return g::VideoSDS(tiny_pipeline(), kPrompt, o, negative, /*free_text_encoder*/ false);
}

at::Generator seeded(uint64_t seed) { return at::detail::createCPUGenerator(seed); }

// Rendered-looking frames: #N by H by W by 3 in [0, 1], a leaf requiring grad.
at::Tensor frames(int64_t n, int64_t h, int64_t w, uint64_t seed = 1) {
  at::Generator gen = seeded(seed);
  return at::rand({n, h, w, 3}, gen).requires_grad_(true);
}

}  // namespace

TEST(VideoSDS, latent_gradient_is_g_and_loss_is_half_its_squared_norm) {
  g::VideoSDS sds = make_sds({});
  at::Tensor x = frames(3, 32, 32);
  g::SDSTrace trace;
  const g::SDSStep s = sds.step(x, seeded(7), &trace);
  ASSERT_EQ(s.loss.dim(), 0);
  EXPECT_EQ(s.loss.scalar_type(), at::kFloat);
  ASSERT_EQ(trace.latents.sizes(), (std::vector<int64_t>{1, 4, 3, 4, 4}));
  s.loss.backward();
  ASSERT_TRUE(trace.latents.grad().defined());
  EXPECT_TRUE(at::equal(trace.latents.grad(), trace.grad));  // ∂L/∂z = g exactly
  const double g2 = trace.grad.to(at::kDouble).square().sum().item<double>();
  EXPECT_NEAR(s.loss.item<double>(), 0.5 * g2, 1e-6 * g2);
  EXPECT_NEAR(s.grad_norm, std::sqrt(g2), 1e-9 * std::sqrt(g2));
  EXPECT_GT(s.grad_norm, 0.0);
}

TEST(VideoSDS, gradients_reach_the_frames_finite_and_nonzero) {
  g::VideoSDS sds = make_sds({});
  at::Tensor x = frames(4, 32, 32);
  sds.step(x, seeded(3)).loss.backward();
  ASSERT_TRUE(x.grad().defined());
  EXPECT_TRUE(at::isfinite(x.grad()).all().item<bool>());
  EXPECT_GT(x.grad().abs().max().item<double>(), 0.0);
  // Every frame receives gradient (the augmentation and the VAE act on all of them).
  for (int64_t f = 0; f < 4; ++f) EXPECT_GT(x.grad()[f].abs().sum().item<double>(), 0.0) << f;
}

TEST(VideoSDS, same_seed_is_bit_identical_and_other_seeds_differ) {
  g::VideoSDS sds = make_sds({});
  auto run = [&](uint64_t seed, g::SDSTrace* tr) {
    at::Tensor x = frames(3, 32, 32);
    const g::SDSStep s = sds.step(x, seeded(seed), tr);
    s.loss.backward();
    return std::make_pair(s, x.grad());
  };
  g::SDSTrace t1, t2, t3;
  const auto a = run(11, &t1), b = run(11, &t2), c = run(12, &t3);
  EXPECT_EQ(a.first.t, b.first.t);
  EXPECT_TRUE(at::equal(a.first.loss, b.first.loss));
  EXPECT_TRUE(at::equal(a.second, b.second));
  EXPECT_FALSE(at::equal(t1.noise, t3.noise));
  EXPECT_FALSE(at::equal(a.second, c.second));
  EXPECT_TRUE(a.first.t != c.first.t || t1.augment.endpoints != t3.augment.endpoints);
}

TEST(VideoSDS, recipe_matches_a_manual_computation) {
  g::SDSOptions o;
  o.guidance_scale = 50;
  g::VideoSDS sds = make_sds(o);
  at::Tensor x = frames(2, 32, 32);
  g::SDSTrace trace;
  const g::SDSStep s = sds.step(x, seeded(21), &trace);

  // Replay the draws in the documented order from an identically seeded generator.
  at::Generator gen = seeded(21);
  const g::AugmentParams ap = g::sample_augment(32, 32, gen, o.augment_options);
  EXPECT_EQ(ap.endpoints, trace.augment.endpoints);
  EXPECT_EQ(ap.crop_top, trace.augment.crop_top);
  at::NoGradGuard no_grad;
  m::TextToVideoPipeline p = tiny_pipeline();
  const at::Tensor aug = g::apply_augment(x.detach().permute({0, 3, 1, 2}), ap);  // [2, 3, 32, 32]
  EXPECT_TRUE(at::equal(aug, trace.augmented.detach()));
  const m::LatentDistribution post = p.vae->encode(aug * 2 - 1);
  const at::Tensor z = (post.mean + post.std() * at::randn(post.mean.sizes(), gen)) * 0.18215;  // [2, 4, 4, 4]
  const at::Tensor latents = z.unsqueeze(0).permute({0, 2, 1, 3, 4});                    // [1, 4, 2, 4, 4]
  EXPECT_TRUE(at::allclose(latents, trace.latents.detach(), 1e-5, 1e-6));
  const int64_t t = at::randint(50, 949, {1}, gen).item<int64_t>();
  EXPECT_EQ(t, s.t);
  const at::Tensor eps = at::randn({1, 4, 2, 4, 4}, gen);
  EXPECT_TRUE(at::equal(eps, trace.noise));
  const double abar = p.scheduler.alphas_cumprod()[t].item<double>();
  const at::Tensor zt = std::sqrt(abar) * trace.latents.detach() + std::sqrt(1 - abar) * eps;
  EXPECT_TRUE(at::allclose(zt, trace.noisy_latents, 1e-5, 1e-6));
  const at::Tensor emb = p.encode_prompt(p.tokenize({"", kPrompt}));  // [uncond; cond]
  const auto out = p.unet->forward(at::cat({trace.noisy_latents, trace.noisy_latents}), at::full({2}, t, at::kLong), emb)
                       .chunk(2);
  const at::Tensor eps_hat = out[0] + 50.0 * (out[1] - out[0]);
  const at::Tensor want = (1 - abar) * (eps_hat - eps);
  EXPECT_TRUE(at::allclose(trace.grad, want, 1e-4, 1e-5)) << (trace.grad - want).abs().max().item<double>();
  EXPECT_NEAR(sds.weight(t), 1 - abar, 1e-7);
}

TEST(VideoSDS, frame_gradient_is_the_encoder_vector_jacobian_product_of_g) {
  g::VideoSDS sds = make_sds({});
  at::Tensor x = frames(2, 32, 32);
  g::SDSTrace trace;
  sds.step(x, seeded(31), &trace).loss.backward();
  // Replay augmentation and posterior sample with grad, then push g back by hand: x.grad = Jᵀ g.
  at::Generator gen = seeded(31);
  const g::AugmentParams ap = g::sample_augment(32, 32, gen);
  m::TextToVideoPipeline p = tiny_pipeline();
  at::Tensor x2 = x.detach().clone().requires_grad_(true);
  const m::LatentDistribution post = p.vae->encode(g::apply_augment(x2.permute({0, 3, 1, 2}), ap) * 2 - 1);
  const at::Tensor z = (post.mean + post.std() * at::randn(post.mean.sizes(), gen)) * 0.18215;  // [2, 4, 4, 4]
  z.unsqueeze(0).permute({0, 2, 1, 3, 4}).backward(trace.grad);
  ASSERT_TRUE(x2.grad().defined());
  EXPECT_TRUE(at::allclose(x.grad(), x2.grad(), 1e-4, 1e-7)) << (x.grad() - x2.grad()).abs().max().item<double>();
}

TEST(VideoSDS, guidance_scale_one_uses_only_the_conditional_branch) {
  g::SDSOptions o;
  o.guidance_scale = 1;
  g::VideoSDS a = make_sds(o), b = make_sds(o, "ugly, blurry");
  g::SDSTrace ta, tb;
  at::Tensor x = frames(2, 32, 32);
  const g::SDSStep sa = a.step(x, seeded(5), &ta), sb = b.step(x, seeded(5), &tb);
  EXPECT_FALSE(ta.eps_uncond.defined());
  EXPECT_TRUE(at::equal(ta.grad, tb.grad));  // the negative prompt does not matter at s = 1
  at::NoGradGuard no_grad;
  m::TextToVideoPipeline p = tiny_pipeline();
  const at::Tensor cond = p.encode_prompt(p.tokenize({kPrompt}));
  const at::Tensor eps_c = p.unet->forward(ta.noisy_latents, at::full({1}, sa.t, at::kLong), cond);
  const at::Tensor want = static_cast<float>(a.weight(sa.t)) * (eps_c - ta.noise);
  EXPECT_TRUE(at::allclose(ta.grad, want, 1e-5, 1e-6));
  // With s = 50 the same draw gives a different g (the unconditional branch enters).
  g::SDSOptions o50;
  g::VideoSDS c = make_sds(o50);
  g::SDSTrace tc;
  c.step(x, seeded(5), &tc);
  EXPECT_FALSE(at::allclose(tc.grad, ta.grad, 1e-3, 1e-4));
}

TEST(VideoSDS, timesteps_stay_within_the_inclusive_range) {
  g::SDSOptions o;
  o.t_min = 10;
  o.t_max = 13;
  o.augment = false;
  g::VideoSDS sds = make_sds(o);
  const at::Tensor x = at::rand({1, 32, 32, 3});
  at::Generator gen = seeded(9);
  std::set<int64_t> seen;
  for (int i = 0; i < 40; ++i) seen.insert(sds.step(x, gen).t);
  EXPECT_EQ(seen, (std::set<int64_t>{10, 11, 12, 13}));
  g::VideoSDS def = make_sds({});
  for (int i = 0; i < 12; ++i) {
    const int64_t t = def.step(x, gen).t;
    ASSERT_TRUE(t >= 50 && t <= 948) << t;
  }
}

TEST(VideoSDS, same_noise_for_frames_and_posterior_mean) {
  g::SDSOptions o;
  o.same_noise_for_frames = true;
  o.sample_posterior = false;
  o.augment = false;
  g::VideoSDS sds = make_sds(o);
  const at::Tensor x = at::rand({3, 32, 32, 3});
  g::SDSTrace t1, t2;
  sds.step(x, seeded(1), &t1);
  sds.step(x, seeded(2), &t2);
  for (int64_t f = 1; f < 3; ++f) EXPECT_TRUE(at::equal(t1.noise.select(2, f), t1.noise.select(2, 0)));
  // The posterior mean and no augmentation: the latents do not depend on the seed.
  EXPECT_TRUE(at::equal(t1.latents, t2.latents));
  EXPECT_FALSE(at::equal(t1.noise, t2.noise));
}

TEST(VideoSDS, frame_count_and_size_come_from_the_input) {
  g::VideoSDS sds = make_sds({});
  at::Tensor x = frames(5, 32, 64);
  g::SDSTrace trace;
  sds.step(x, seeded(4), &trace).loss.backward();
  EXPECT_EQ(trace.latents.sizes(), (std::vector<int64_t>{1, 4, 5, 4, 8}));
  EXPECT_EQ(x.grad().sizes(), x.sizes());
}

TEST(VideoSDS, bad_input_and_options_are_errors) {
  EXPECT_THROW(
      {
        g::SDSOptions o;
        o.t_max = 1000;
        make_sds(o);
      },
      aniclipart::Error);
  EXPECT_THROW(
      {
        g::SDSOptions o;
        o.t_min = 500;
        o.t_max = 400;
        make_sds(o);
      },
      aniclipart::Error);
  g::VideoSDS sds = make_sds({});
  EXPECT_THROW(sds.step(at::rand({2, 3, 32, 32}), seeded(1)), aniclipart::Error);  // channels-first
  EXPECT_THROW(sds.step(at::rand({2, 30, 32, 3}), seeded(1)), aniclipart::Error);  // not a multiple of 8
  // Non-finite values reach g: a clear error, as the official assertion.
  at::Tensor bad = at::rand({2, 32, 32, 3});
  bad[0][3][3][0] = std::nanf("");
  try {
    sds.step(bad, seeded(1));
    FAIL() << "expected an error";
  } catch (const aniclipart::Error& e) {
    EXPECT_EQ(e.kind(), aniclipart::ErrorKind::Internal);
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST(VideoSDS, frees_the_text_encoder_and_accepts_precomputed_embeddings) {
  g::VideoSDS freed(tiny_pipeline(), kPrompt, {}, "", /*free_text_encoder*/ true);
  EXPECT_TRUE(freed.pipeline().text_encoder.is_empty());
  EXPECT_FALSE(tiny_pipeline().text_encoder.is_empty());  // the caller's copy keeps its own holder
  EXPECT_EQ(freed.text_embeddings().sizes(), (std::vector<int64_t>{2, 77, 32}));
  g::VideoSDS pre(tiny_pipeline(), freed.text_embeddings(), {});
  const at::Tensor x = at::rand({2, 32, 32, 3});
  EXPECT_TRUE(at::equal(freed.step(x, seeded(3)).loss, pre.step(x, seeded(3)).loss));
  EXPECT_THROW(g::VideoSDS(tiny_pipeline(), at::zeros({1, 77, 32}), {}), aniclipart::Error);
}
