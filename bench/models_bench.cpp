// Benchmarks of the model networks (Google Benchmark). Real-architecture runs use random weights (no
// checkpoint is needed); they are slow on the CPU, so they run one iteration.
#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

#include "aniclipart/models/clip/clip_model.h"
#include "aniclipart/models/text/clip_text_model.h"
#include "aniclipart/models/unet3d/unet3d.h"
#include "aniclipart/models/vae/autoencoder_kl.h"
#include "test_paths.h"

namespace m = aniclipart::models;

namespace {

m::UNet3DConditionModel random_unet(const std::string& config_rel) {
  m::UNet3DConditionModel unet(m::UNet3DConfig::from_file(aniclipart::test::shared_path(config_rel)),
                               at::TensorOptions().dtype(at::kFloat));
  m::init_random_weights(*unet, 0);
  unet->eval();
  return unet;
}

// One CFG-batch UNet3D forward: latent [B, 4, F, h, w], text [B, 77, D].
void run_unet(benchmark::State& state, const std::string& config_rel, int64_t b, int64_t f, int64_t hw) {
  m::UNet3DConditionModel unet = random_unet(config_rel);
  at::NoGradGuard no_grad;
  const int64_t d = unet->config.cross_attention_dim;
  const at::Tensor x = at::randn({b, unet->config.in_channels, f, hw, hw});
  const at::Tensor ctx = at::randn({b, 77, d});
  const at::Tensor t = at::full({b}, 500, at::kLong);
  for (auto _ : state) {
    at::Tensor y = unet->forward(x, t, ctx);
    benchmark::DoNotOptimize(y.data_ptr());
  }
  state.counters["threads"] = at::get_num_threads();
}

// The real text-to-video-ms-1.7b UNet3D (1.41 B parameters, 5.6 GB fp32), latent (2, 4, 24, 32, 32) with
// encoder_hidden_states (2, 77, 1024): one SDS step's UNet call with classifier-free guidance.
void BM_UNet3DForward_Real_B2F24_32x32(benchmark::State& state) {
  run_unet(state, "fixtures/manifests/real_configs/text-to-video-ms-1.7b/unet/config.json", 2, 24, 32);
}
BENCHMARK(BM_UNet3DForward_Real_B2F24_32x32)->Iterations(1)->Unit(benchmark::kSecond);

// The same network with 2 frames: cost is linear in F (t2v-networks.md §6), so this is the CPU-feasible
// figure on a loaded machine; × 12 estimates F = 24.
void BM_UNet3DForward_Real_B2F2_32x32(benchmark::State& state) {
  run_unet(state, "fixtures/manifests/real_configs/text-to-video-ms-1.7b/unet/config.json", 2, 2, 32);
}
BENCHMARK(BM_UNet3DForward_Real_B2F2_32x32)->Iterations(1)->Unit(benchmark::kSecond);

// The tiny fixture architecture (900 k parameters): overhead-dominated, for regressions in the glue code.
void BM_UNet3DForward_Tiny_B2F3_8x8(benchmark::State& state) {
  run_unet(state, "fixtures/tiny-t2v/unet/config.json", 2, 3, 8);
}
BENCHMARK(BM_UNet3DForward_Tiny_B2F3_8x8)->Unit(benchmark::kMillisecond);

// The real VAE encoder forward + backward on 4 frames of 256² (SDS differentiates through it).
void BM_VAEEncodeBackward_Real_4x256(benchmark::State& state) {
  m::AutoencoderKL vae(m::VAEConfig::from_file(aniclipart::test::shared_path(
                           "fixtures/manifests/real_configs/text-to-video-ms-1.7b/vae/config.json")),
                       at::TensorOptions().dtype(at::kFloat));
  m::init_random_weights(*vae, 1);
  for (auto& p : vae->parameters()) p.requires_grad_(false);
  vae->set_encoder_checkpointing(state.range(0) != 0);
  const at::Tensor image = at::rand({4, 3, 256, 256}) * 2 - 1;
  for (auto _ : state) {
    at::Tensor x = image.clone().requires_grad_(true);
    at::Tensor z = vae->encode(x).mean;
    z.sum().backward();
    benchmark::DoNotOptimize(x.grad().data_ptr());
  }
}
BENCHMARK(BM_VAEEncodeBackward_Real_4x256)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

// The real text-to-video-ms-1.7b text encoder (CLIPTextModel, 23 layers × 1024, 340 M parameters) with random
// weights on the [uncond, cond] batch (2, 77): run once per prompt by the pipeline.
void BM_TextEncoderForward_Real_B2(benchmark::State& state) {
  m::CLIPTextModel te(m::load_clip_text_config(aniclipart::test::shared_path(
      "fixtures/manifests/real_configs/text-to-video-ms-1.7b/text_encoder/config.json")));
  m::randomize_parameters(*te, 0.02, 2);
  at::NoGradGuard no_grad;
  const at::Tensor ids = at::randint(0, 49408, {2, 77}, at::kLong);
  for (auto _ : state) {
    m::CLIPTextOutput o = te->forward(ids);
    benchmark::DoNotOptimize(o.last_hidden_state.data_ptr());
  }
  state.counters["threads"] = at::get_num_threads();
}
BENCHMARK(BM_TextEncoderForward_Real_B2)->Iterations(3)->Unit(benchmark::kMillisecond);

// CLIP ViT-B/32 image embedding (CLIPConfig defaults = openai/clip-vit-base-patch32) of a batch of 24 frames at
// 224², as the CLIP-score evaluation of one 24-frame animation does.
void BM_CLIPImageEmbed_ViTB32_24x224(benchmark::State& state) {
  m::CLIPModel clip(m::CLIPConfig{});
  m::randomize_parameters(*clip, 0.02, 3);
  at::NoGradGuard no_grad;
  const at::Tensor px = at::randn({24, 3, 224, 224});
  for (auto _ : state) {
    at::Tensor e = m::l2_normalize(clip->get_image_features(px));
    benchmark::DoNotOptimize(e.data_ptr());
  }
  state.counters["threads"] = at::get_num_threads();
}
BENCHMARK(BM_CLIPImageEmbed_ViTB32_24x224)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
