// The TextToVideoSD pipeline (diffusers TextToVideoSDPipeline / VideoToVideoSDPipeline): CLIP text
// encoder → DDIM sampling of the UNet3D with classifier-free guidance → VAE decode. Also the SDEdit-style
// video-to-video variant (init latents noised to a strength, then denoised).
// Layouts: latents [B, 4, F, h, w]; videos [B, F, 3, H, W] (frames-major, as diffusers' "pt" output).
#pragma once

#include <ATen/core/Generator.h>

#include <string>
#include <vector>

#include "aniclipart/models/scheduler/ddim.h"
#include "aniclipart/models/text/clip_text_model.h"
#include "aniclipart/models/text/clip_tokenizer.h"
#include "aniclipart/models/unet3d/unet3d.h"
#include "aniclipart/models/vae/autoencoder_kl.h"

namespace aniclipart::models {

/// Sampling settings.
struct SamplingOptions {
  int64_t num_inference_steps = 50;
  double guidance_scale = 9.0;  ///< classifier-free guidance scale; ≤ 1 runs the conditional branch only
  double eta = 0.0;             ///< DDIM η (0 = deterministic)
  c10::optional<at::Generator> generator;  ///< for η > 0 and for video-to-video noise
};

/// The five components of a text-to-video-ms-1.7b style folder (model_index.json layout).
struct TextToVideoPipeline {
  CLIPTokenizer tokenizer;
  CLIPTextModel text_encoder{nullptr};
  UNet3DConditionModel unet{nullptr};
  AutoencoderKL vae{nullptr};
  DDIMScheduler scheduler{SchedulerConfig{}};

  /// Loads every component from a diffusers pipeline folder `dir` (tokenizer/, text_encoder/, unet/, vae/,
  /// scheduler/). `variant` (e.g. "fp16") selects weight files for text_encoder/unet/vae; weights are
  /// converted to options.dtype on options.device. Errors name the missing or malformed file.
  static TextToVideoPipeline load(const std::string& dir, const ModelOptions& options = {},
                                  const std::string& variant = "");

  /// Tokenises prompts as the pipeline does (max_length 77 padding, truncation).
  /// @return [N, 77] int64 CPU
  at::Tensor tokenize(const std::vector<std::string>& prompts) const;

  /// Text-encoder last_hidden_state (after final_layer_norm), no attention mask.
  /// @param input_ids [N, L] int64 → [N, L, D] in the UNet's dtype/device
  at::Tensor encode_prompt(const at::Tensor& input_ids);

  /// DDIM sampling from `latents` over the scheduler's timesteps (set by options.num_inference_steps).
  /// @param latents [B, 4, F, h, w] start latents (scaled by init_noise_sigma, 1 for DDIM)
  /// @param cond    [B, S, D] prompt embeddings; @param uncond [B, S, D] negative-prompt embeddings
  /// @return        [B, 4, F, h, w] final latents (UNet dtype)
  at::Tensor sample(const at::Tensor& latents, const at::Tensor& cond, const at::Tensor& uncond,
                    const SamplingOptions& options);

  /// SDEdit video-to-video: init latents are noised to the timestep reached after skipping
  /// (1 − strength) of the steps, then denoised over the remaining steps.
  /// @param init_latents [B, 4, F, h, w] (already scaled by vae scaling_factor)
  /// @param strength     in (0, 1]: 1 = start from (almost) pure noise, small = stay close to the input
  at::Tensor video_to_video(const at::Tensor& init_latents, const at::Tensor& cond, const at::Tensor& uncond,
                            double strength, const SamplingOptions& options);

  /// Decodes latents to a video in [0, 1]: (vae.decode(latents / scaling_factor) / 2 + 0.5).clamp(0, 1).
  /// @param latents [B, 4, F, h, w] → [B, F, 3, 8h, 8w] float32
  at::Tensor decode_latents(const at::Tensor& latents);

  /// Encodes a video in [−1, 1] to scaled latents (mean of the posterior, or a sample with `generator`).
  /// @param video [B, F, 3, H, W] → [B, 4, F, H/8, W/8] · scaling_factor. Differentiable.
  at::Tensor encode_video(const at::Tensor& video, c10::optional<at::Generator> generator = c10::nullopt);

  /// The timesteps video_to_video runs for `strength` (diffusers get_timesteps), descending.
  at::Tensor strength_timesteps(int64_t num_inference_steps, double strength);
};

/// One classifier-free-guided ε prediction: the UNet on cat([x, x]) with cat([uncond, cond]), combined as
/// ε_u + s·(ε_c − ε_u); with s ≤ 1 only the conditional pass runs.
/// @param x [B, 4, F, h, w]; t int64 0-d; cond/uncond [B, S, D] → [B, 4, F, h, w]
at::Tensor guided_noise_prediction(UNet3DConditionModel& unet, const at::Tensor& x, const at::Tensor& t,
                                   const at::Tensor& cond, const at::Tensor& uncond, double guidance_scale);

}  // namespace aniclipart::models
