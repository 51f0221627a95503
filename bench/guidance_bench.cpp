// Benchmarks of the video SDS step (Google Benchmark): forward (augmentation, VAE encode with autograd,
// UNet3D with classifier-free guidance) + backward to the frames; and of the image SDS step (Stable
// Diffusion 1.5's UNet2D per frame, frames resized to 512²). The tiny fixture pipeline, and the real
// text-to-video-ms-1.7b architecture on random weights (no checkpoint needed; slow on the CPU, so at
// reduced frame counts and one iteration). Peak RSS is the process's high-water mark (run one benchmark
// per process with --benchmark_filter for a per-case figure).
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>

#include "aniclipart/guidance/image_sds.h"
#include "aniclipart/guidance/video_sds.h"
#include "aniclipart/models/unet3d/conv_norm.h"
#include "test_paths.h"

namespace g = aniclipart::guidance;
namespace m = aniclipart::models;

namespace {

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// The real architecture with random weights: UNet3D, VAE and the real scheduler config; no text encoder
// (random [uncond; cond] embeddings instead).
m::TextToVideoPipeline real_random_pipeline() {
  const std::string dir = aniclipart::test::shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b");
  m::TextToVideoPipeline p;
  p.unet = m::UNet3DConditionModel(m::UNet3DConfig::from_file(dir + "/unet/config.json"),
                                   at::TensorOptions().dtype(at::kFloat));
  m::init_random_weights(*p.unet, 0);
  p.vae = m::AutoencoderKL(m::VAEConfig::from_file(dir + "/vae/config.json"), at::TensorOptions().dtype(at::kFloat));
  m::init_random_weights(*p.vae, 1);
  p.scheduler = m::DDIMScheduler(m::SchedulerConfig::from_file(dir + "/scheduler/scheduler_config.json"));
  return p;
}

// One SDS step (video or image) with forward + backward to the frames [F, px, px, 3]; per-phase means as
// counters (`augment_name`: what the first phase is called for this loss).
template <typename SDS, typename Trace>
void run_sds_step(benchmark::State& state, SDS& sds, int64_t frames, int64_t px, const char* augment_name) {
  const at::Tensor base = at::rand({frames, px, px, 3});
  double aug = 0, enc = 0, unet = 0, bwd = 0;
  int64_t step = 0;
  for (auto _ : state) {
    at::Tensor x = base.clone().requires_grad_(true);
    Trace trace;
    trace.time_phases = true;
    const g::SDSStep s = sds.step(x, at::detail::createCPUGenerator(1000 + step++), &trace);
    const auto t0 = std::chrono::steady_clock::now();
    s.loss.backward();
    bwd += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    aug += trace.augment_ms;
    enc += trace.encode_ms;
    unet += trace.unet_ms;
    benchmark::DoNotOptimize(x.grad().data_ptr());
  }
  const double n = static_cast<double>(step);
  state.counters[augment_name] = aug / n;
  state.counters["vae_encode_fwd_ms"] = enc / n;
  state.counters["unet_cfg_ms"] = unet / n;
  state.counters["vae_backward_ms"] = bwd / n;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
  state.counters["threads"] = at::get_num_threads();
}

void run_step(benchmark::State& state, g::VideoSDS& sds, int64_t frames, int64_t px) {
  run_sds_step<g::VideoSDS, g::SDSTrace>(state, sds, frames, px, "augment_ms");
}

g::VideoSDS& tiny_sds() {
  static g::VideoSDS sds(m::TextToVideoPipeline::load(aniclipart::test::shared_path("fixtures/tiny-t2v")),
                         "a woman dancing", g::SDSOptions{});
  return sds;
}

// The tiny fixture pipeline (UNet 0.9 M, VAE 0.44 M parameters): the glue and the augmentation dominate.
void BM_SDSStep_Tiny_F24_64px(benchmark::State& state) { run_step(state, tiny_sds(), 24, 64); }
BENCHMARK(BM_SDSStep_Tiny_F24_64px)->Iterations(5)->Unit(benchmark::kMillisecond);

// At 256² (32×32 latents) the tiny UNet's 4-channel heads make its unfused spatial attention scores
// (48·heads × 1024 × 1024) the cost: an artefact of the fixture's head width, not of the real model.
void BM_SDSStep_Tiny_F24_256px(benchmark::State& state) { run_step(state, tiny_sds(), 24, 256); }
BENCHMARK(BM_SDSStep_Tiny_F24_256px)->Iterations(1)->Unit(benchmark::kMillisecond);

// The real architecture at 256² (32×32 latents) with `range(0)` frames (24 is the official count; the CPU
// figure uses fewer, the cost is about linear in frames).
void BM_SDSStep_Real_256px(benchmark::State& state) {
  static m::TextToVideoPipeline p = real_random_pipeline();
  const at::Tensor emb = at::randn({2, 77, p.unet->config.cross_attention_dim});
  g::VideoSDS sds(p, emb, g::SDSOptions{});
  run_step(state, sds, state.range(0), 256);
}
BENCHMARK(BM_SDSStep_Real_256px)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

// ---- image SDS (the paper's ablation) ---------------------------------------------------------------------

// Stable Diffusion 1.5's architecture with random weights: UNet2D (859.5 M parameters), the VAE (the same
// configuration as text-to-video-ms-1.7b's) and the SD 1.5 scheduler config.
m::TextToImagePipeline sd15_random_pipeline() {
  const std::string configs = aniclipart::test::shared_path("fixtures/manifests/real_configs/");
  m::TextToImagePipeline p;
  p.unet = m::UNet2DConditionModel(m::UNet2DConfig::from_file(configs + "stable-diffusion-v1-5/unet/config.json"),
                                   at::TensorOptions().dtype(at::kFloat));
  m::init_random_weights(*p.unet, 0);
  p.vae = m::AutoencoderKL(m::VAEConfig::from_file(configs + "text-to-video-ms-1.7b/vae/config.json"),
                           at::TensorOptions().dtype(at::kFloat));
  m::init_random_weights(*p.vae, 1);
  p.scheduler =
      m::DDIMScheduler(m::SchedulerConfig::from_file(configs + "stable-diffusion-v1-5/scheduler/scheduler_config.json"));
  return p;
}

// One image-SDS step + backward on `frames` renders of px² (resized to the options' image size).
void run_image_step(benchmark::State& state, g::ImageSDS& sds, int64_t frames, int64_t px) {
  run_sds_step<g::ImageSDS, g::ImageSDSTrace>(state, sds, frames, px, "augment_resize_ms");
}

// The tiny-sd fixture: 6 unique poses (the default 24 frames, 2 loops) at 64² → 8² latents.
void BM_ImageSDSStep_Tiny_Q6_64px(benchmark::State& state) {
  static g::ImageSDS sds(m::TextToImagePipeline::load(aniclipart::test::shared_path("fixtures/tiny-sd")),
                         "a dog wagging its tail", [] { g::ImageSDSOptions o; o.image_size = 64; return o; }());
  run_image_step(state, sds, 6, 64);
}
BENCHMARK(BM_ImageSDSStep_Tiny_Q6_64px)->Iterations(5)->Unit(benchmark::kMillisecond);

// The real SD 1.5 architecture: `range(0)` frames rendered at 256², resized to 512² (64² latents), CFG 100.
// The default run has Q = 6 unique poses; the CPU figure uses one (the cost is about linear in frames).
void BM_ImageSDSStep_Real_512px(benchmark::State& state) {
  static m::TextToImagePipeline p = sd15_random_pipeline();
  const at::Tensor emb = at::randn({2, 77, p.unet->config.cross_attention_dim});
  g::ImageSDS sds(p, emb, g::ImageSDSOptions{});
  run_image_step(state, sds, state.range(0), 256);
}
BENCHMARK(BM_ImageSDSStep_Real_512px)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
