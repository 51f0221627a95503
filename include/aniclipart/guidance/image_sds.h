// Image Score Distillation Sampling with Stable Diffusion 1.x: the paper's ablation "video SDS → image SDS"
// (DreamFusion / VectorFusion applied per frame). Per step: frames → the same shared augmentation as the
// video loss → resized (differentiably) to the UNet's resolution → 2x − 1 → VAE encode WITH autograd →
// posterior sample · scaling_factor → one t ~ U{t_min … t_max} for the step, ε ~ N(0, I) per frame →
// z_t = add_noise(z, ε, t) → UNet2D (no grad) on [z_t; z_t] with [uncond; cond] per frame →
// ε̂ = ε_u + s(ε_c − ε_u) → g = (1 − ᾱ_t)(ε̂ − ε) → loss with ∂loss/∂z = g. Frames are independent
// images: nothing ties one frame to the next but the trajectories themselves (docs/guidance.md).
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>

#include "aniclipart/guidance/augment.h"
#include "aniclipart/guidance/video_sds.h"
#include "aniclipart/models/pipeline/text_to_image.h"

namespace aniclipart::guidance {

/// Image-SDS settings; defaults follow DreamFusion / VectorFusion with Stable Diffusion.
struct ImageSDSOptions {
  double guidance_scale = 100;       ///< classifier-free guidance scale s (DreamFusion: 100)
  int64_t t_min = 20, t_max = 980;   ///< timestep range, inclusive (DreamFusion's U[0.02, 0.98] of 1000)
  int64_t image_size = 512;          ///< frames are resized to image_size² px (512 → 64² latents for SD 1.5)
  bool augment = true;               ///< the video loss's shared augmentation, before resizing
  AugmentOptions augment_options;
  bool sample_posterior = true;      ///< VAE posterior sample, else its mean
  bool checkpoint_encoder = false;   ///< recompute VAE encoder activations in backward (less memory)
};

/// Optional look inside one step (tests, benchmarks).
struct ImageSDSTrace {
  AugmentParams augment;      ///< parameters drawn (identity when augmentation is off)
  at::Tensor resized;         ///< [N, 3, S, S] float32 in [0, 1]: what the VAE saw (before 2x − 1)
  at::Tensor latents;         ///< [N, 4, S/8, S/8] float32 z (in the graph; retain_grad() set)
  at::Tensor noise;           ///< [N, 4, S/8, S/8] float32 ε
  at::Tensor noisy_latents;   ///< [N, 4, S/8, S/8] z_t in the UNet dtype
  at::Tensor eps_uncond, eps_cond;  ///< [N, 4, S/8, S/8] float32 (eps_uncond undefined when s = 1)
  at::Tensor grad;            ///< [N, 4, S/8, S/8] float32 g
  bool time_phases = false;   ///< synchronise the device between phases and fill the times below
  double augment_ms = 0, encode_ms = 0, unet_ms = 0;
};

class ImageSDS {
 public:
  /// Takes a loaded SD pipeline (dtype/device are those of its weights), embeds [uncond = negative_prompt;
  /// cond = prompt] once (77 tokens padded with the tokenizer's own pad token), freezes the VAE and UNet
  /// parameters and, with free_text_encoder, releases the text encoder. Error(Usage) for invalid options.
  ImageSDS(models::TextToImagePipeline pipeline, const std::string& prompt, const ImageSDSOptions& options,
           const std::string& negative_prompt = "", bool free_text_encoder = true);

  /// Same with precomputed embeddings [2, S, D] = [uncond; cond] (benchmarks on random weights).
  ImageSDS(models::TextToImagePipeline pipeline, const at::Tensor& text_embeddings, const ImageSDSOptions& options);

  /// One image-SDS evaluation over a batch of frames.
  /// @param frames #N by H by W by 3 float32 RGB in [0, 1] on white (usually requiring grad through the
  ///               renderer), any size and device (moved to the model's, resized to image_size²).
  /// @param gen    source of ALL randomness, in this order: augmentation, VAE posterior sample, t, noise
  ///               (a CPU generator gives identical streams on every device).
  /// @return loss 0-d float32 = 0.5‖g‖² (loss.backward() sends g back to the frames), the step's t, ‖g‖.
  ///         Error(Internal) if g is not finite.
  SDSStep step(const at::Tensor& frames, at::Generator gen, ImageSDSTrace* trace = nullptr);

  /// [2, S, D] = [uncond; cond] in the UNet dtype/device.
  const at::Tensor& text_embeddings() const { return embeddings_; }
  const ImageSDSOptions& options() const { return options_; }
  models::TextToImagePipeline& pipeline() { return pipeline_; }
  /// w(t) = 1 − ᾱ_t (float32 ᾱ as diffusers).
  double weight(int64_t t) const;

 private:
  void init();
  models::TextToImagePipeline pipeline_;
  ImageSDSOptions options_;
  at::Tensor embeddings_;  // [2, S, D]
};

/// Resizes frames [N, C, H, W] to [N, C, size, size] differentiably: bilinear (half-pixel centres),
/// antialiased when shrinking; the identity when the size already matches.
at::Tensor resize_frames(const at::Tensor& frames, int64_t size);

}  // namespace aniclipart::guidance
