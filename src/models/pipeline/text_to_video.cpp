#include "aniclipart/models/pipeline/text_to_video.h"

#include <ATen/ATen.h>

#include <algorithm>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/model_resolve.h"

namespace aniclipart::models {

at::Tensor guided_noise_prediction(UNet3DConditionModel& unet, const at::Tensor& x, const at::Tensor& t,
                                   const at::Tensor& cond, const at::Tensor& uncond, double guidance_scale) {
  if (guidance_scale <= 1.0) return unet->forward(x, t, cond);                      // [B, 4, F, h, w]
  const at::Tensor both = unet->forward(at::cat({x, x}), t, at::cat({uncond, cond}));  // [2B, 4, F, h, w]
  auto parts = both.chunk(2);                                                       // ε_u, ε_c
  return parts[0] + guidance_scale * (parts[1] - parts[0]);                         // [B, 4, F, h, w]
}

TextToVideoPipeline TextToVideoPipeline::load(const std::string& dir, const ModelOptions& options,
                                              const std::string& variant) {
  require_files(dir, {"tokenizer/vocab.json", "tokenizer/merges.txt", "text_encoder/config.json", "unet/config.json",
                      "vae/config.json", "scheduler/scheduler_config.json"},
                "text-to-video pipeline");
  TextToVideoPipeline p;
  p.tokenizer = CLIPTokenizer::load(dir + "/tokenizer");
  p.text_encoder = load_clip_text_model(dir + "/text_encoder", options, variant);
  p.unet = load_unet3d(dir + "/unet", options, variant);
  p.vae = load_autoencoder_kl(dir + "/vae", options, variant);
  p.scheduler = DDIMScheduler(SchedulerConfig::from_file(dir + "/scheduler/scheduler_config.json"));
  return p;
}

at::Tensor TextToVideoPipeline::tokenize(const std::vector<std::string>& prompts) const {
  return tokenizer.encode_batch(prompts).input_ids;  // [N, 77]
}

at::Tensor TextToVideoPipeline::encode_prompt(const at::Tensor& input_ids) {
  ANICLIPART_CHECK(input_ids.dim() == 2, "input_ids must have shape [N, L], got ", input_ids.sizes());
  const auto& w = unet->conv_in->weight;
  return text_encoder->forward(input_ids).last_hidden_state.to(w.device(), w.scalar_type());  // [N, L, D]
}

at::Tensor TextToVideoPipeline::strength_timesteps(int64_t num_inference_steps, double strength) {
  ANICLIPART_CHECK(strength > 0.0 && strength <= 1.0, "strength must be in (0, 1], got ", strength);
  scheduler.set_timesteps(num_inference_steps);
  const int64_t init = std::min<int64_t>(static_cast<int64_t>(num_inference_steps * strength), num_inference_steps);
  const int64_t start = std::max<int64_t>(num_inference_steps - init, 0);
  return scheduler.timesteps().slice(0, start);
}

namespace {
// The DDIM loop over `timesteps` (the scheduler's inference step count must already be set).
at::Tensor denoise(UNet3DConditionModel& unet, const DDIMScheduler& scheduler, at::Tensor latents,
                   const at::Tensor& timesteps, const at::Tensor& cond, const at::Tensor& uncond,
                   const SamplingOptions& o) {
  for (int64_t i = 0; i < timesteps.size(0); ++i) {
    const int64_t t = timesteps[i].item<int64_t>();
    const at::Tensor t_tensor = at::scalar_tensor(t, at::TensorOptions().dtype(at::kLong).device(latents.device()));
    const at::Tensor eps = guided_noise_prediction(unet, latents, t_tensor, cond, uncond, o.guidance_scale);  // [B,4,F,h,w]
    latents = scheduler.step(eps, t, latents, o.eta, o.generator).prev_sample;                          // [B,4,F,h,w]
  }
  return latents;
}

void check_embeddings(const at::Tensor& latents, const at::Tensor& cond, const at::Tensor& uncond) {
  ANICLIPART_CHECK(latents.dim() == 5, "latents must have shape [B, 4, F, h, w], got ", latents.sizes());
  ANICLIPART_CHECK(cond.dim() == 3 && cond.size(0) == latents.size(0), "cond must have shape [", latents.size(0),
                   ", S, D], got ", cond.sizes());
  ANICLIPART_CHECK(uncond.sizes() == cond.sizes(), "uncond must have the shape of cond ", cond.sizes(), ", got ",
                   uncond.sizes());
}
}  // namespace

at::Tensor TextToVideoPipeline::sample(const at::Tensor& latents, const at::Tensor& cond, const at::Tensor& uncond,
                                       const SamplingOptions& o) {
  check_embeddings(latents, cond, uncond);
  at::NoGradGuard no_grad;
  scheduler.set_timesteps(o.num_inference_steps);
  const at::Tensor start = latents * scheduler.init_noise_sigma();                 // [B, 4, F, h, w]
  return denoise(unet, scheduler, start, scheduler.timesteps(), cond, uncond, o);
}

at::Tensor TextToVideoPipeline::video_to_video(const at::Tensor& init_latents, const at::Tensor& cond,
                                               const at::Tensor& uncond, double strength, const SamplingOptions& o) {
  check_embeddings(init_latents, cond, uncond);
  at::NoGradGuard no_grad;
  const at::Tensor ts = strength_timesteps(o.num_inference_steps, strength);
  ANICLIPART_CHECK(ts.numel() > 0, "strength ", strength, " leaves no denoising step of ", o.num_inference_steps);
  const at::Tensor noise = at::randn(init_latents.sizes(), o.generator, init_latents.options());   // [B,4,F,h,w]
  const at::Tensor t0 = ts.slice(0, 0, 1).repeat({init_latents.size(0)});                         // [B]
  const at::Tensor noisy = scheduler.add_noise(init_latents, noise, t0);                          // [B,4,F,h,w]
  return denoise(unet, scheduler, noisy, ts, cond, uncond, o);
}

at::Tensor TextToVideoPipeline::decode_latents(const at::Tensor& latents) {
  ANICLIPART_CHECK(latents.dim() == 5, "latents must have shape [B, 4, F, h, w], got ", latents.sizes());
  const int64_t b = latents.size(0), c = latents.size(1), f = latents.size(2), h = latents.size(3), w = latents.size(4);
  at::Tensor z = latents * (1.0 / vae->config.scaling_factor);                         // [B, 4, F, h, w]
  z = z.permute({0, 2, 1, 3, 4}).reshape({b * f, c, h, w});                           // [B·F, 4, h, w]
  const at::Tensor image = vae->decode(z);                                            // [B·F, 3, H, W]
  at::Tensor video = image.reshape({b, f, image.size(1), image.size(2), image.size(3)}).to(at::kFloat);  // [B,F,3,H,W]
  return (video / 2 + 0.5).clamp(0, 1);                                               // [B, F, 3, H, W]
}

at::Tensor TextToVideoPipeline::encode_video(const at::Tensor& video, c10::optional<at::Generator> generator) {
  ANICLIPART_CHECK(video.dim() == 5 && video.size(2) == 3, "video must have shape [B, F, 3, H, W], got ",
                   video.sizes());
  const int64_t b = video.size(0), f = video.size(1);
  const LatentDistribution post = vae->encode(video.flatten(0, 1));                   // [B·F, 4, h, w]
  const at::Tensor z = (generator ? post.sample(generator) : post.mean) * vae->config.scaling_factor;
  return z.view({b, f, z.size(1), z.size(2), z.size(3)}).permute({0, 2, 1, 3, 4});    // [B, 4, F, h, w]
}

}  // namespace aniclipart::models
