// Video Score Distillation Sampling with a text-to-video diffusion model (ModelScope T2V family), exactly the
// recipe of the official AniClipart `losses.py` (reference-implementation.md §2, t2v-networks.md §5.1):
// frames → shared augmentation → 2x − 1 → VAE encode WITH autograd → posterior sample · scaling_factor →
// t ~ U{t_min … t_max}, ε ~ N(0, I), z_t = add_noise(z, ε, t) → UNet3D (no grad) on [z_t; z_t] with
// [uncond; cond] → ε̂ = ε_u + s(ε_c − ε_u) → g = (1 − ᾱ_t)(ε̂ − ε) → loss with ∂loss/∂z = g.
// See docs/guidance.md for every option and what differs from the official code.
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>

#include "aniclipart/guidance/augment.h"
#include "aniclipart/models/pipeline/text_to_video.h"

namespace aniclipart::guidance {

/// SDS settings; defaults are the official ones.
struct SDSOptions {
  double guidance_scale = 50;      ///< classifier-free guidance scale s
  int64_t t_min = 50, t_max = 948;  ///< timestep range, inclusive (official randint(50, 949))
  bool augment = true;             ///< shared frame augmentation (perspective 0.5, resized crop 0.4–1)
  AugmentOptions augment_options;
  bool same_noise_for_frames = false;  ///< one noise frame repeated over all frames
  bool sample_posterior = true;        ///< VAE posterior sample (official), else its mean
  bool checkpoint_encoder = false;     ///< recompute VAE encoder activations in backward (less memory)
};

/// The result of one SDS step.
struct SDSStep {
  at::Tensor loss;  ///< 0-d float32 on the model's device, = 0.5‖g‖²; differentiable, ∂loss/∂latents = g exactly
  int64_t t = 0;    ///< the timestep drawn
  double grad_norm = 0;  ///< ‖g‖ (L2 over all latent entries)
};

/// Optional look inside one step (tests, previews, benchmarks). Tensors are filled when a trace is passed.
struct SDSTrace {
  AugmentParams augment;     ///< parameters drawn (identity when augmentation is off)
  at::Tensor augmented;      ///< #N by 3 by H by W float32 in [0, 1]: what the VAE saw (before 2x − 1)
  at::Tensor latents;        ///< [1, 4, N, h, w] float32 z (in the graph; retain_grad() set, so after
                             ///< loss.backward() latents.grad() = g)
  at::Tensor noise;          ///< [1, 4, N, h, w] float32 ε
  at::Tensor noisy_latents;  ///< [1, 4, N, h, w] z_t in the model dtype (the UNet input)
  at::Tensor eps_uncond, eps_cond;  ///< [1, 4, N, h, w] float32 UNet outputs (eps_uncond undefined when s ≤ 1)
  at::Tensor grad;           ///< [1, 4, N, h, w] float32 g
  /// When true, the step synchronises the device between phases and fills the times below (benchmarks).
  bool time_phases = false;
  double augment_ms = 0, encode_ms = 0, unet_ms = 0;
};

class VideoSDS {
 public:
  /// Takes a loaded pipeline (models::TextToVideoPipeline::load; dtype/device are those of its weights),
  /// embeds [uncond = negative_prompt (default ""); cond = prompt] once (77-token padding, as the official
  /// code), freezes the VAE and UNet parameters (no weight gradients), sets VAE encoder checkpointing from
  /// the options and, with free_text_encoder, releases the text encoder. Error(Usage) for invalid options.
  VideoSDS(models::TextToVideoPipeline pipeline, const std::string& prompt, const SDSOptions& options,
           const std::string& negative_prompt = "", bool free_text_encoder = true);

  /// Same with precomputed embeddings (benchmarks on random weights; no text encoder needed).
  /// @param text_embeddings [2, S, D] = [uncond; cond], any float dtype/device (converted to the UNet's)
  VideoSDS(models::TextToVideoPipeline pipeline, const at::Tensor& text_embeddings, const SDSOptions& options);

  /// One SDS evaluation.
  /// @param frames #N by H by W by 3 float32 RGB in [0, 1] on white (usually requiring grad through the
  ///               renderer); any device (moved to the model's). H, W: multiples of the VAE factor (8) whose
  ///               latent size the UNet accepts (multiples of 64 px for the 4-level UNet).
  /// @param gen    source of ALL randomness, in this order: augmentation, VAE posterior sample, t, noise.
  ///               A CPU generator draws on the CPU and moves the draws to the device (identical streams on
  ///               every device); a generator of the model's device draws there. Seeding one generator per
  ///               step (seed, step) makes runs bit-identical and resumable.
  /// @param trace  optional: intermediate tensors and phase times
  /// @return loss 0-d float32 (call loss.backward() to send g back to the frames), t, ‖g‖.
  ///         Error(Internal) if g is not finite (the official code asserts the same).
  SDSStep step(const at::Tensor& frames, at::Generator gen, SDSTrace* trace = nullptr);

  /// [2, S, D] = [uncond; cond] in the UNet dtype/device.
  const at::Tensor& text_embeddings() const { return embeddings_; }
  const SDSOptions& options() const { return options_; }
  /// The pipeline (text encoder released when asked); e.g. for decoding previews.
  models::TextToVideoPipeline& pipeline() { return pipeline_; }
  /// w(t) = 1 − ᾱ_t from the scheduler config (float32 ᾱ as diffusers).
  double weight(int64_t t) const;

 private:
  void init();
  models::TextToVideoPipeline pipeline_;
  SDSOptions options_;
  at::Tensor embeddings_;  // [2, S, D]
};

}  // namespace aniclipart::guidance
