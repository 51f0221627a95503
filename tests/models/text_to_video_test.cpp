#include "aniclipart/models/pipeline/text_to_video.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"
#include "models/parity_util.h"
#include "test_paths.h"

namespace m = aniclipart::models;
using aniclipart::test::shared_path;

TEST(TextToVideoPipeline, end_to_end_parity_two_ddim_steps_cfg9) {
  m::TextToVideoPipeline p = m::TextToVideoPipeline::load(shared_path("fixtures/tiny-t2v"));
  const auto data = m::safetensors_load_all(shared_path("fixtures/parity/pipeline_e2e.safetensors"));
  // The tokenizer reproduces the fixture's ids (prompt and the empty negative prompt).
  EXPECT_TRUE(at::equal(p.tokenize({"A panda playing guitar on a beach, 4k"}), data.at("prompt_input_ids")));
  EXPECT_TRUE(at::equal(p.tokenize({""}), data.at("negative_input_ids")));

  at::NoGradGuard no_grad;
  const at::Tensor cond = p.encode_prompt(data.at("prompt_input_ids"));
  const at::Tensor uncond = p.encode_prompt(data.at("negative_input_ids"));
  m::SamplingOptions o;
  o.num_inference_steps = 2;
  o.guidance_scale = 9.0;
  const at::Tensor latents = p.sample(data.at("init_latents"), cond, uncond, o);
  EXPECT_TRUE(at::equal(p.scheduler.timesteps(), data.at("timesteps")));
  const double rel_lat = aniclipart::test::rel_l2(latents, data.at("final_latents"));
  const at::Tensor video = p.decode_latents(latents);
  ASSERT_EQ(video.sizes(), data.at("video").sizes());
  const double rel_vid = aniclipart::test::rel_l2(video, data.at("video"));
  std::cout << "[parity] pipeline_e2e final_latents: rel-L2 " << rel_lat << ", max-abs "
            << aniclipart::test::max_abs(latents, data.at("final_latents")) << "; video: rel-L2 " << rel_vid
            << ", max-abs " << aniclipart::test::max_abs(video, data.at("video")) << "\n";
  EXPECT_LE(rel_lat, 3e-5);
  EXPECT_LE(rel_vid, 3e-5);
  EXPECT_GE(video.min().item<float>(), 0.0f);
  EXPECT_LE(video.max().item<float>(), 1.0f);
}

TEST(TextToVideoPipeline, strength_selects_the_last_steps) {
  m::TextToVideoPipeline p;
  p.scheduler = m::DDIMScheduler(m::SchedulerConfig::from_file(shared_path("fixtures/tiny-t2v/scheduler/scheduler_config.json")));
  // 10 steps: timesteps 901, 801, …, 1; strength 0.5 keeps the last five.
  EXPECT_TRUE(at::equal(p.strength_timesteps(10, 0.5), at::tensor({401, 301, 201, 101, 1}, at::kLong)));
  EXPECT_EQ(p.strength_timesteps(10, 1.0).size(0), 10);
  EXPECT_EQ(p.strength_timesteps(10, 0.05).size(0), 0);
  EXPECT_THROW(p.strength_timesteps(10, 0.0), aniclipart::Error);
  EXPECT_THROW(p.strength_timesteps(10, 1.5), aniclipart::Error);
}

TEST(TextToVideoPipeline, video_to_video_is_seeded_and_roundtrips_shapes) {
  m::TextToVideoPipeline p = m::TextToVideoPipeline::load(shared_path("fixtures/tiny-t2v"));
  at::NoGradGuard no_grad;
  at::manual_seed(11);
  const at::Tensor frames = at::rand({1, 2, 3, 32, 32}) * 2 - 1;       // [B, F, 3, H, W] in [−1, 1]
  const at::Tensor init = p.encode_video(frames);                       // [1, 4, 2, 4, 4]
  ASSERT_EQ(init.sizes(), (std::vector<int64_t>{1, 4, 2, 4, 4}));
  const at::Tensor ids = p.tokenize({"a dancing cat", ""});
  const at::Tensor emb = p.encode_prompt(ids);
  const at::Tensor cond = emb.slice(0, 0, 1), uncond = emb.slice(0, 1, 2);
  m::SamplingOptions o;
  o.num_inference_steps = 4;
  o.guidance_scale = 7.5;
  o.generator = at::detail::createCPUGenerator(42);
  const at::Tensor a = p.video_to_video(init, cond, uncond, 0.5, o);
  o.generator = at::detail::createCPUGenerator(42);
  const at::Tensor b = p.video_to_video(init, cond, uncond, 0.5, o);
  o.generator = at::detail::createCPUGenerator(43);
  const at::Tensor c = p.video_to_video(init, cond, uncond, 0.5, o);
  EXPECT_EQ(a.sizes(), init.sizes());
  EXPECT_TRUE(at::equal(a, b));
  EXPECT_FALSE(at::allclose(a, c));
  EXPECT_EQ(p.decode_latents(a).sizes(), frames.sizes());
}

TEST(guided_noise_prediction, scale_one_is_the_conditional_prediction) {
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path("fixtures/tiny-t2v/unet"));
  at::NoGradGuard no_grad;
  at::manual_seed(2);
  const at::Tensor x = at::randn({1, 4, 2, 8, 8}), cond = at::randn({1, 6, 32}), uncond = at::randn({1, 6, 32});
  const at::Tensor t = at::scalar_tensor(300, at::kLong);
  const at::Tensor eps_c = unet->forward(x, t, cond), eps_u = unet->forward(x, t, uncond);
  EXPECT_TRUE(at::allclose(m::guided_noise_prediction(unet, x, t, cond, uncond, 1.0), eps_c));
  EXPECT_TRUE(at::allclose(m::guided_noise_prediction(unet, x, t, cond, uncond, 5.0), eps_u + 5.0 * (eps_c - eps_u),
                           1e-4, 1e-5));
}
