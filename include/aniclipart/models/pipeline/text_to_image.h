// The Stable Diffusion 1.x pipeline folder (diffusers StableDiffusionPipeline: model_index.json, tokenizer/,
// text_encoder/, unet/, vae/, scheduler/), as far as image Score Distillation Sampling needs it: the CLIP text
// encoder, the image UNet, the VAE encoder and the training noise schedule (ᾱ_t). SD 1.5's scheduler folder
// holds a PNDM config; SDS needs only its betas, which DDIMScheduler reads from the same keys.
// Layouts: latents [B, 4, h, w]; images [B, 3, H, W].
#pragma once

#include <string>
#include <vector>

#include "aniclipart/models/scheduler/ddim.h"
#include "aniclipart/models/text/clip_text_model.h"
#include "aniclipart/models/text/clip_tokenizer.h"
#include "aniclipart/models/unet2d/unet2d.h"
#include "aniclipart/models/vae/autoencoder_kl.h"

namespace aniclipart::models {

/// The components of a stable-diffusion-v1-5 style folder.
struct TextToImagePipeline {
  CLIPTokenizer tokenizer;
  CLIPTextModel text_encoder{nullptr};
  UNet2DConditionModel unet{nullptr};
  AutoencoderKL vae{nullptr};
  DDIMScheduler scheduler{SchedulerConfig{}};

  /// Loads every component from a diffusers pipeline folder `dir`. `variant` (e.g. "fp16") selects
  /// weight files for text_encoder/unet/vae; weights are converted to options.dtype on options.device.
  /// Errors name the missing or malformed file; a unet/ whose _class_name is not UNet2DConditionModel
  /// (e.g. a text-to-video folder) is refused by name.
  static TextToImagePipeline load(const std::string& dir, const ModelOptions& options = {},
                                  const std::string& variant = "");

  /// Tokenises prompts as the pipeline does (max_length 77, padded with the tokenizer's own pad token:
  /// `<|endoftext|>` = 49407 for SD 1.5), truncation. @return [N, 77] int64 CPU
  at::Tensor tokenize(const std::vector<std::string>& prompts) const;

  /// Text-encoder last_hidden_state, no attention mask.
  /// @param input_ids [N, L] int64 → [N, L, D] in the UNet's dtype/device
  at::Tensor encode_prompt(const at::Tensor& input_ids);

  /// Encodes images in [−1, 1] to scaled latents (posterior mean, or a sample with `generator`).
  /// @param images [B, 3, H, W] → [B, 4, H/8, W/8] · scaling_factor in the VAE dtype. Differentiable.
  at::Tensor encode_images(const at::Tensor& images, c10::optional<at::Generator> generator = c10::nullopt);
};

/// One classifier-free-guided ε prediction of the image UNet: one call on cat([x, x]) with
/// cat([uncond, cond]), combined as ε_u + s·(ε_c − ε_u); with s ≤ 1 only the conditional pass runs.
/// @param x [B, 4, h, w]; t int64 0-d, [1] or [B]; cond/uncond [B, S, D] → [B, 4, h, w]
at::Tensor guided_noise_prediction(UNet2DConditionModel& unet, const at::Tensor& x, const at::Tensor& t,
                                   const at::Tensor& cond, const at::Tensor& uncond, double guidance_scale);

}  // namespace aniclipart::models
