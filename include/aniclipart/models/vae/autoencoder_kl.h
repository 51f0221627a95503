// AutoencoderKL (diffusers; the Stable-Diffusion VAE used by text-to-video-ms-1.7b), built from its
// config.json. Per-frame image autoencoder, spatial factor 8 for 4 blocks (t2v-networks.md §4).
// Module names equal the current diffusers keys; the legacy mid-block attention names of files written
// by diffusers < 0.17 (`query/key/value/proj_attn`) are accepted through vae_legacy_key_alias().
#pragma once

#include <ATen/core/Generator.h>

#include <functional>
#include <string>
#include <vector>

#include "aniclipart/models/unet3d/resnet.h"
#include "aniclipart/models/vae/vae_config.h"

namespace aniclipart::models {

/// Single-head spatial self-attention with its own GroupNorm and a residual (diffusers Attention as used by
/// the VAE mid block): group_norm → to_q/to_k/to_v (with bias) → softmax(q kᵀ/√C) v → to_out.0 → + x.
struct VAEAttentionImpl : torch::nn::Module {
  VAEAttentionImpl(int64_t channels, int64_t groups, const at::TensorOptions& options);
  /// x [N, C, H, W] → [N, C, H, W].
  at::Tensor forward(const at::Tensor& x);
  GroupNorm group_norm{nullptr};
  Linear to_q{nullptr}, to_k{nullptr}, to_v{nullptr}, out{nullptr};  // out = to_out.0
};
TORCH_MODULE(VAEAttention);

/// UNetMidBlock2D without time embedding: resnets.0 → [attentions.0] → resnets.1.
struct VAEMidBlockImpl : torch::nn::Module {
  VAEMidBlockImpl(int64_t channels, int64_t groups, bool with_attention, const at::TensorOptions& options);
  /// x [N, C, H, W] → [N, C, H, W].
  at::Tensor forward(const at::Tensor& x);
  std::vector<VAEAttention> attentions;
  std::vector<ResnetBlock2D> resnets;
};
TORCH_MODULE(VAEMidBlock);

/// DownEncoderBlock2D (resnets + optional `downsamplers.0`, right/bottom padded) or UpDecoderBlock2D
/// (resnets + optional `upsamplers.0`). Resnet GroupNorm eps 1e-6.
struct VAEBlockImpl : torch::nn::Module {
  /// sampler: -1 downsampler, +1 upsampler, 0 none.
  VAEBlockImpl(int64_t in_channels, int64_t out_channels, int64_t num_layers, int64_t groups, int sampler,
               const at::TensorOptions& options);
  /// x [N, in, H, W] → [N, out, H', W'] (H' = H/2 down, 2H up, H otherwise).
  at::Tensor forward(const at::Tensor& x);
  std::vector<ResnetBlock2D> resnets;
  Downsample2D downsampler{nullptr};
  Upsample2D upsampler{nullptr};
};
TORCH_MODULE(VAEBlock);

/// VAE encoder: conv_in → down_blocks → mid_block → conv_norm_out → SiLU → conv_out (2·latent channels).
struct VAEEncoderImpl : torch::nn::Module {
  VAEEncoderImpl(const VAEConfig& config, const at::TensorOptions& options);
  /// x [N, in_channels, H, W] → moments before quant_conv [N, 2·latent, H/f, W/f].
  /// With `checkpointing`, each down block and the mid block keep only their input for backward and are
  /// recomputed there (less memory, one more forward); results and gradients are unchanged. The encoder
  /// must outlive the backward.
  at::Tensor forward(const at::Tensor& x);
  Conv conv_in{nullptr}, conv_out{nullptr};
  std::vector<VAEBlock> down_blocks;
  VAEMidBlock mid_block{nullptr};
  GroupNorm conv_norm_out{nullptr};
  bool checkpointing = false;
  /// A checkpointable part of the encoder (a down block or the mid block).
  using Segment = std::function<at::Tensor(const at::Tensor&)>;

 private:
  std::vector<Segment> segments_;  // one per down block, then the mid block
};
TORCH_MODULE(VAEEncoder);

/// VAE decoder: conv_in → mid_block → up_blocks → conv_norm_out → SiLU → conv_out.
struct VAEDecoderImpl : torch::nn::Module {
  VAEDecoderImpl(const VAEConfig& config, const at::TensorOptions& options);
  /// z [N, latent, h, w] (after post_quant_conv) → [N, out_channels, h·f, w·f].
  at::Tensor forward(const at::Tensor& z);
  Conv conv_in{nullptr}, conv_out{nullptr};
  std::vector<VAEBlock> up_blocks;
  VAEMidBlock mid_block{nullptr};
  GroupNorm conv_norm_out{nullptr};
};
TORCH_MODULE(VAEDecoder);

/// Diagonal Gaussian posterior of the encoder. mean, logvar [N, latent, h, w]; logvar clamped to [−30, 20].
struct LatentDistribution {
  at::Tensor mean;
  at::Tensor logvar;
  /// exp(0.5·logvar), same shape.
  at::Tensor std() const;
  /// mean + std·ε with ε ~ N(0, I) drawn from `generator` (default generator when none); differentiable
  /// w.r.t. mean and logvar (reparameterisation).
  at::Tensor sample(c10::optional<at::Generator> generator = c10::nullopt) const;
};

struct AutoencoderKLImpl : torch::nn::Module {
  /// Builds the module tree of `config` with uninitialised parameters created with `options`.
  AutoencoderKLImpl(const VAEConfig& config, const at::TensorOptions& options = {});
  /// image [N, in_channels, H, W] in [−1, 1] (H, W multiples of the downsample factor give exact sizes)
  /// → posterior over [N, latent, H/f, W/f]. Differentiable (SDS backpropagates through it).
  LatentDistribution encode(const at::Tensor& image);
  /// z [N, latent, h, w] (unscaled: divide latents by scaling_factor first) → [N, out_channels, h·f, w·f].
  at::Tensor decode(const at::Tensor& z);
  /// Recompute activations of the encoder in backward instead of storing them.
  void set_encoder_checkpointing(bool on) { encoder->checkpointing = on; }

  VAEConfig config;
  VAEEncoder encoder{nullptr};
  VAEDecoder decoder{nullptr};
  Conv quant_conv{nullptr}, post_quant_conv{nullptr};
};
TORCH_MODULE(AutoencoderKL);

/// Maps a legacy VAE key to the current name: inside `*.mid_block.attentions.0.`, `query`→`to_q`,
/// `key`→`to_k`, `value`→`to_v`, `proj_attn`→`to_out.0` (diffusers < 0.17 files, e.g. the real
/// text-to-video-ms-1.7b VAE; ref: diffusers ModelMixin._convert_deprecated_attention_blocks). Other keys
/// are returned unchanged.
std::string vae_legacy_key_alias(const std::string& key);

/// Loads an AutoencoderKL from a diffusers folder (`dir`/config.json + diffusion_pytorch_model[.variant]
/// .safetensors), strictly (all problems in one Error(BadInput)), accepting the legacy attention names.
/// Returned in eval mode, parameters in options.dtype on options.device.
AutoencoderKL load_autoencoder_kl(const std::string& dir, const ModelOptions& options = {},
                                  const std::string& variant = "");

}  // namespace aniclipart::models
