// CUDA benchmark of the text-to-video networks at the real architecture with random weights (no
// checkpoint needed): ms per UNet3D forward with classifier-free guidance (batch 2), ms per SDS-style
// step (VAE encoder forward → UNet3D CFG forward → VAE encoder backward), and peak CUDA memory, for
// float16 and bfloat16. Built by bench_t2v.sh against a pip-installed PyTorch (LibTorch only).
//
//   t2v_cuda_bench [--unet-config F] [--vae-config F] [--frames 24] [--latent 32] [--iters 10] [--warmup 3]
//                  [--dtypes fp16,bf16] [--device cuda|cpu] [--no-vae]
//                  [--mode nets|sds|image-sds|all] [--scheduler-config F] [--tiny]
//                  [--sd-unet-config F] [--sd-scheduler-config F] [--image-frames 6] [--image-size 512]
// --device cpu with a tiny config is the smoke test used on machines without a GPU.
// --mode sds (part of the default `all`) times guidance::VideoSDS::step + loss.backward() as the animate loop
// calls it: frames [F, 8·latent, 8·latent, 3] requiring grad → shared augmentation → VAE encode with autograd →
// UNet3D CFG batch 2 → g → backward into the frames, one CPU generator per step; it prints ms per step with
// its breakdown (augment, VAE encode fwd, UNet ×2, VAE backward) and the peak CUDA memory, with VAE encoder
// checkpointing off and on. --mode image-sds (also part of `all`) times guidance::ImageSDS::step + backward with
// Stable Diffusion 1.5's UNet2D (the paper's ablation): --image-frames renders of 256² (the Q unique poses of
// a default run) resized to --image-size² (512 → 64² latents), CFG 100. --tiny: the tiny fixture sizes (4 frames, 8×8 latent, 2 iterations, fp32 on the
// CPU) for a smoke run; pass the tiny configs with --unet-config/--vae-config (bench_t2v.sh --tiny does).
#include <ATen/ATen.h>
#include <c10/core/DeviceGuard.h>
#include <torch/cuda.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/models/unet3d/unet3d.h"
#include "aniclipart/models/vae/autoencoder_kl.h"

#if defined(T2V_BENCH_SDS)
#include <ATen/CPUGeneratorImpl.h>

#include "aniclipart/guidance/image_sds.h"
#include "aniclipart/guidance/video_sds.h"
#include "aniclipart/models/pipeline/text_to_image.h"
#include "aniclipart/models/pipeline/text_to_video.h"
#endif

#if defined(T2V_BENCH_CUDA)
#include <c10/cuda/CUDACachingAllocator.h>
#endif

namespace m = aniclipart::models;

namespace {

struct Args {
  std::string unet_config = "../shared/fixtures/manifests/real_configs/text-to-video-ms-1.7b/unet/config.json";
  std::string vae_config = "../shared/fixtures/manifests/real_configs/text-to-video-ms-1.7b/vae/config.json";
  int64_t frames = 24, latent = 32, iters = 10, warmup = 3;
  std::vector<std::string> dtypes{"fp16", "bf16"};
  std::string device = "cuda";
  bool vae = true;
  std::string mode = "all";  // nets | sds | all
  std::string scheduler_config =
      "../shared/fixtures/manifests/real_configs/text-to-video-ms-1.7b/scheduler/scheduler_config.json";
  std::string sd_unet_config = "../shared/fixtures/manifests/real_configs/stable-diffusion-v1-5/unet/config.json";
  std::string sd_scheduler_config =
      "../shared/fixtures/manifests/real_configs/stable-diffusion-v1-5/scheduler/scheduler_config.json";
  int64_t image_frames = 6, image_size = 512;
  bool tiny = false;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw aniclipart::usage_error(k + " needs a value");
      return argv[++i];
    };
    if (k == "--unet-config") a.unet_config = next();
    else if (k == "--vae-config") a.vae_config = next();
    else if (k == "--frames") a.frames = std::stoll(next());
    else if (k == "--latent") a.latent = std::stoll(next());
    else if (k == "--iters") a.iters = std::stoll(next());
    else if (k == "--warmup") a.warmup = std::stoll(next());
    else if (k == "--device") a.device = next();
    else if (k == "--no-vae") a.vae = false;
    else if (k == "--mode") a.mode = next();
    else if (k == "--scheduler-config") a.scheduler_config = next();
    else if (k == "--sd-unet-config") a.sd_unet_config = next();
    else if (k == "--sd-scheduler-config") a.sd_scheduler_config = next();
    else if (k == "--image-frames") a.image_frames = std::stoll(next());
    else if (k == "--image-size") a.image_size = std::stoll(next());
    else if (k == "--tiny") {
      a.tiny = true;
      a.image_frames = 2;
      a.image_size = 64;
      a.frames = 4;
      a.latent = 8;
      a.iters = 2;
      a.warmup = 1;
    }
    else if (k == "--dtypes") {
      a.dtypes.clear();
      std::stringstream ss(next());
      for (std::string d; std::getline(ss, d, ',');) a.dtypes.push_back(d);
    } else {
      throw aniclipart::usage_error("unknown option " + k);
    }
  }
  if (a.mode != "nets" && a.mode != "sds" && a.mode != "image-sds" && a.mode != "all")
    throw aniclipart::usage_error("--mode must be nets, sds, image-sds or all, got " + a.mode);
  return a;
}

void sync(const at::Device& d) {
  if (d.is_cuda()) torch::cuda::synchronize(d.index() < 0 ? -1 : d.index());
}

void reset_peak(const at::Device& d) {
#if defined(T2V_BENCH_CUDA)
  if (d.is_cuda()) c10::cuda::CUDACachingAllocator::resetPeakStats(d.index() < 0 ? 0 : d.index());
#endif
  (void)d;
}

double peak_gib(const at::Device& d) {
#if defined(T2V_BENCH_CUDA)
  if (d.is_cuda()) {
    const auto stats = c10::cuda::CUDACachingAllocator::getDeviceStats(d.index() < 0 ? 0 : d.index());
    return static_cast<double>(stats.allocated_bytes[0].peak) / (1024.0 * 1024.0 * 1024.0);
  }
#endif
  (void)d;
  return -1.0;  // not measured on the CPU
}

std::string peak_text(double gib) {
  if (gib < 0) return "n/a (CPU)";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GiB", gib);
  return buf;
}

// Mean milliseconds of `fn` over `iters` runs after `warmup` runs.
template <typename Fn>
double time_ms(const at::Device& d, int64_t warmup, int64_t iters, Fn fn) {
  for (int64_t i = 0; i < warmup; ++i) fn();
  sync(d);
  const auto t0 = std::chrono::steady_clock::now();
  for (int64_t i = 0; i < iters; ++i) fn();
  sync(d);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::milli>(t1 - t0).count() / static_cast<double>(iters);
}

void run_dtype(const Args& a, const at::Device& device, const std::string& name, at::ScalarType dtype) {
  const auto opts = at::TensorOptions().device(device).dtype(dtype);
  m::UNet3DConditionModel unet(m::UNet3DConfig::from_file(a.unet_config), opts);
  m::init_random_weights(*unet, 0);
  unet->eval();
  for (auto& p : unet->parameters()) p.requires_grad_(false);
  const int64_t d = unet->config.cross_attention_dim, c = unet->config.in_channels;

  at::manual_seed(0);
  const at::Tensor text = at::randn({2, 77, d}, opts);                       // [uncond, cond]
  const at::Tensor x = at::randn({1, c, a.frames, a.latent, a.latent}, opts);  // [1, 4, F, h, w]
  const at::Tensor t = at::full({2}, 500, at::TensorOptions().dtype(at::kLong).device(device));

  reset_peak(device);
  const double unet_ms = time_ms(device, a.warmup, a.iters, [&] {
    at::NoGradGuard g;
    at::Tensor eps = unet->forward(at::cat({x, x}), t, text);                  // [2, 4, F, h, w]
  });
  const double unet_peak = peak_gib(device);
  std::printf("%s  unet3d forward (CFG batch 2, F=%lld, %lldx%lld latent): %.1f ms/iter, peak %s\n", name.c_str(),
              static_cast<long long>(a.frames), static_cast<long long>(a.latent), static_cast<long long>(a.latent),
              unet_ms, peak_text(unet_peak).c_str());

  if (!a.vae) return;
  m::AutoencoderKL vae(m::VAEConfig::from_file(a.vae_config), opts);
  m::init_random_weights(*vae, 1);
  vae->eval();
  for (auto& p : vae->parameters()) p.requires_grad_(false);
  const int64_t px = a.latent * vae->config.downsample_factor();
  const at::Tensor frames = at::rand({a.frames, 3, px, px}, opts) * 2 - 1;    // rendered frames in [−1, 1]
  const at::Tensor noise = at::randn({1, c, a.frames, a.latent, a.latent}, opts);
  for (bool checkpoint : {false, true}) {
    vae->set_encoder_checkpointing(checkpoint);
    reset_peak(device);
    const double step_ms = time_ms(device, a.warmup, a.iters, [&] {
      at::Tensor img = frames.clone().requires_grad_(true);                     // [F, 3, H, W]
      at::Tensor z = vae->encode(img).mean * vae->config.scaling_factor;        // [F, 4, h, w]
      z = z.unsqueeze(0).permute({0, 2, 1, 3, 4});                              // [1, 4, F, h, w]
      at::Tensor grad;
      {
        at::NoGradGuard g;
        const at::Tensor zt = z.detach() * 0.5257 + noise * 0.8507;            // add_noise at t = 500
        const auto eps = unet->forward(at::cat({zt, zt}), t, text).chunk(2);    // ε_u, ε_c
        grad = (eps[0] + 7.5 * (eps[1] - eps[0]) - noise) * 0.7237;             // w(t)·(ε̂ − ε)
      }
      z.backward(grad);                                                         // into the frames
    });
    std::printf("%s  SDS step = vae encode fwd + unet CFG fwd + vae encode bwd (%lld frames %lldx%lld, "
                "checkpointing %s): %.1f ms/iter, peak %s\n",
                name.c_str(), static_cast<long long>(a.frames), static_cast<long long>(px),
                static_cast<long long>(px), checkpoint ? "on" : "off", step_ms, peak_text(peak_gib(device)).c_str());
  }
}


#if defined(T2V_BENCH_SDS)
// Mean milliseconds per phase of one SDS step + backward (video or image), after the warm-up steps.
struct StepTimes {
  double total = 0, augment = 0, encode = 0, unet = 0, backward = 0;
};

template <typename Trace, typename SDS>
StepTimes time_sds_steps(SDS& sds, const at::Tensor& base, const Args& a, const at::Device& device) {
  StepTimes t;
  int64_t counted = 0;
  for (int64_t i = 0; i < a.warmup + a.iters; ++i) {
    at::Tensor x = base.clone().requires_grad_(true);
    Trace trace;
    trace.time_phases = true;
    sync(device);
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = sds.step(x, at::detail::createCPUGenerator(static_cast<uint64_t>(1000 + i)), &trace);
    const auto t1 = std::chrono::steady_clock::now();
    s.loss.backward();
    sync(device);
    const auto t2 = std::chrono::steady_clock::now();
    if (i < a.warmup) continue;
    t.augment += trace.augment_ms;
    t.encode += trace.encode_ms;
    t.unet += trace.unet_ms;
    t.backward += std::chrono::duration<double, std::milli>(t2 - t1).count();
    t.total += std::chrono::duration<double, std::milli>(t2 - t0).count();
    ++counted;
  }
  const double n = static_cast<double>(std::max<int64_t>(counted, 1));
  t.total /= n, t.augment /= n, t.encode /= n, t.unet /= n, t.backward /= n;
  return t;
}

// guidance::VideoSDS step + backward at the configured architecture with random weights.
void run_sds(const Args& a, const at::Device& device, const std::string& name, at::ScalarType dtype) {
  const auto opts = at::TensorOptions().device(device).dtype(dtype);
  m::TextToVideoPipeline p;
  p.unet = m::UNet3DConditionModel(m::UNet3DConfig::from_file(a.unet_config), opts);
  m::init_random_weights(*p.unet, 0);
  p.vae = m::AutoencoderKL(m::VAEConfig::from_file(a.vae_config), opts);
  m::init_random_weights(*p.vae, 1);
  p.scheduler = m::DDIMScheduler(m::SchedulerConfig::from_file(a.scheduler_config));
  at::manual_seed(0);
  const at::Tensor text = at::randn({2, 77, p.unet->config.cross_attention_dim}, opts);  // [uncond; cond]
  const int64_t px = a.latent * p.vae->config.downsample_factor();
  const at::Tensor base = at::rand({a.frames, px, px, 3}, at::TensorOptions().device(device));  // rendered frames
  for (bool checkpoint : {false, true}) {
    aniclipart::guidance::SDSOptions o;  // the official settings: s = 50, t ∈ [50, 948], augmentation on
    o.checkpoint_encoder = checkpoint;
    aniclipart::guidance::VideoSDS sds(p, text, o);
    reset_peak(device);
    const StepTimes t = time_sds_steps<aniclipart::guidance::SDSTrace>(sds, base, a, device);
    std::printf("%s  VideoSDS step + backward (%lld frames %lldx%lld, CFG 50, augmentation on, checkpointing %s): "
                "%.1f ms/step = augment %.1f + VAE encode fwd %.1f + UNet x2 %.1f + VAE backward %.1f; peak %s\n",
                name.c_str(), static_cast<long long>(a.frames), static_cast<long long>(px),
                static_cast<long long>(px), checkpoint ? "on" : "off", t.total, t.augment, t.encode, t.unet,
                t.backward, peak_text(peak_gib(device)).c_str());
  }
}

// guidance::ImageSDS step + backward with SD 1.5's UNet2D (random weights) and the VAE.
void run_image_sds(const Args& a, const at::Device& device, const std::string& name, at::ScalarType dtype) {
  const auto opts = at::TensorOptions().device(device).dtype(dtype);
  m::TextToImagePipeline p;
  p.unet = m::UNet2DConditionModel(m::UNet2DConfig::from_file(a.sd_unet_config), opts);
  m::init_random_weights(*p.unet, 0);
  p.vae = m::AutoencoderKL(m::VAEConfig::from_file(a.vae_config), opts);
  m::init_random_weights(*p.vae, 1);
  p.scheduler = m::DDIMScheduler(m::SchedulerConfig::from_file(a.sd_scheduler_config));
  at::manual_seed(0);
  const at::Tensor text = at::randn({2, 77, p.unet->config.cross_attention_dim}, opts);  // [uncond; cond]
  const int64_t px = a.tiny ? 32 : 256;  // the render size; ImageSDS resizes to image_size
  const at::Tensor base = at::rand({a.image_frames, px, px, 3}, at::TensorOptions().device(device));
  for (bool checkpoint : {false, true}) {
    aniclipart::guidance::ImageSDSOptions o;  // s = 100, t ∈ [20, 980], augmentation on
    o.image_size = a.image_size;
    o.checkpoint_encoder = checkpoint;
    aniclipart::guidance::ImageSDS sds(p, text, o);
    reset_peak(device);
    const StepTimes t = time_sds_steps<aniclipart::guidance::ImageSDSTrace>(sds, base, a, device);
    std::printf("%s  ImageSDS step + backward (SD 1.5 UNet2D, %lld frames %lldx%lld -> %lldx%lld, CFG 100, "
                "checkpointing %s): %.1f ms/step = augment+resize %.1f + VAE encode fwd %.1f + UNet x2 %.1f + VAE "
                "backward %.1f; peak %s\n",
                name.c_str(), static_cast<long long>(a.image_frames), static_cast<long long>(px),
                static_cast<long long>(px), static_cast<long long>(a.image_size), static_cast<long long>(a.image_size),
                checkpoint ? "on" : "off", t.total, t.augment, t.encode, t.unet, t.backward,
                peak_text(peak_gib(device)).c_str());
  }
}
#endif

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    const at::Device device(a.device);
    if (device.is_cuda() && !torch::cuda::is_available())
      throw aniclipart::usage_error("--device cuda: no CUDA device visible to LibTorch");
    std::printf("t2v_cuda_bench: device %s, unet %s, iters %lld (warmup %lld)\n", device.str().c_str(),
                a.unet_config.c_str(), static_cast<long long>(a.iters), static_cast<long long>(a.warmup));
    for (const auto& d : a.dtypes) {
      const at::ScalarType dt = d == "fp16" ? at::kHalf : d == "bf16" ? at::kBFloat16 : d == "fp32" ? at::kFloat
                                                                                                   : at::kByte;
      if (dt == at::kByte) throw aniclipart::usage_error("--dtypes entries must be fp16, bf16 or fp32, got " + d);
      if (a.mode == "nets" || a.mode == "all") run_dtype(a, device, d, dt);
#if defined(T2V_BENCH_SDS)
      if (a.mode == "sds" || a.mode == "all") run_sds(a, device, d, dt);
      if (a.mode == "image-sds" || a.mode == "all") run_image_sds(a, device, d, dt);
#else
      if (a.mode != "nets") throw aniclipart::usage_error("--mode " + a.mode + ": built without the guidance module");
#endif
    }
    return 0;
  } catch (const aniclipart::Error& e) {
    std::fprintf(stderr, "t2v_cuda_bench: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "t2v_cuda_bench: %s\n", e.what());
    return 3;
  }
}
