// The UNets' down, mid and up blocks (diffusers CrossAttnDownBlock3D / DownBlock3D,
// UNetMidBlock3DCrossAttn, CrossAttnUpBlock3D / UpBlock3D; t2v-networks.md §2.3). Each layer j is
// resnets.j → temp_convs.j [→ attentions.j → temp_attentions.j]. Frames are batch-major: N = B·F.
// With Block3DOptions::temporal false the same blocks are the image UNet's (CrossAttnDownBlock2D /
// DownBlock2D, UNetMidBlock2DCrossAttn, CrossAttnUpBlock2D / UpBlock2D): resnets.j [→ attentions.j],
// no temporal layers, and the 2-D registration order (attentions before resnets).
#pragma once

#include <functional>
#include <vector>

#include "aniclipart/models/unet3d/resnet.h"
#include "aniclipart/models/unet3d/transformer.h"

namespace aniclipart::models {

/// Settings every block shares.
struct Block3DOptions {
  int64_t temb_channels = 1280;      ///< time-embedding width
  int64_t groups = 32;               ///< norm_num_groups
  double eps = 1e-5;                 ///< resnet GroupNorm eps (norm_eps)
  int64_t head_dim = 64;             ///< channels per attention head (UNet3D's attention_head_dim)
  int64_t num_heads = 0;             ///< > 0: this many heads of C / num_heads channels instead (UNet2D's
                                     ///< attention_head_dim, which diffusers uses as the head count)
  int64_t cross_attention_dim = 1024;
  bool temporal = true;              ///< false: no temp_convs / temp_attentions (the UNet2D blocks)
  bool linear_projection = true;     ///< transformer proj_in/proj_out Linear; false: 1×1 Conv (SD 1.5)
  at::TensorOptions tensor_options;  ///< dtype/device of the parameters
};

/// CrossAttnDownBlock3D (with_attention) or DownBlock3D.
struct DownBlock3DImpl : torch::nn::Module {
  DownBlock3DImpl(int64_t in_channels, int64_t out_channels, int64_t num_layers, bool with_attention,
                  bool add_downsample, int64_t downsample_padding, const Block3DOptions& o);
  /// x [N, in, H, W], temb [N, temb], context [N, S, cross] (unused without attention) →
  /// [N, out, H', W'] (H' = H/2 with a downsampler). Appends each layer's output, and the
  /// downsampler's, to `skips`.
  at::Tensor forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context, int64_t num_frames,
                     std::vector<at::Tensor>& skips);
  std::vector<ResnetBlock2D> resnets;
  std::vector<TemporalConvLayer> temp_convs;
  std::vector<Transformer2DModel> attentions;
  std::vector<TransformerTemporalModel> temp_attentions;
  Downsample2D downsampler{nullptr};
};
TORCH_MODULE(DownBlock3D);

/// UNetMidBlock3DCrossAttn: resnets.0 → temp_convs.0 → attentions.0 → temp_attentions.0 → resnets.1 → temp_convs.1.
struct MidBlock3DImpl : torch::nn::Module {
  MidBlock3DImpl(int64_t channels, double output_scale, const Block3DOptions& o);
  /// x [N, C, H, W] → [N, C, H, W].
  at::Tensor forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context, int64_t num_frames);
  std::vector<ResnetBlock2D> resnets;
  std::vector<TemporalConvLayer> temp_convs;
  std::vector<Transformer2DModel> attentions;
  std::vector<TransformerTemporalModel> temp_attentions;
};
TORCH_MODULE(MidBlock3D);

/// CrossAttnUpBlock3D (with_attention) or UpBlock3D. Resnet j takes cat([x, skip], dim 1):
/// x has prev_out_channels (j = 0) or out_channels; the skip has in_channels for the last layer, else out_channels.
struct UpBlock3DImpl : torch::nn::Module {
  UpBlock3DImpl(int64_t in_channels, int64_t prev_out_channels, int64_t out_channels, int64_t num_layers,
                bool with_attention, bool add_upsample, const Block3DOptions& o);
  /// x [N, prev_out, H, W]; pops num_layers tensors from the back of `skips` → [N, out, 2H, 2W] with an
  /// upsampler (or upsample_size when given), else [N, out, H, W].
  at::Tensor forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context, int64_t num_frames,
                     std::vector<at::Tensor>& skips, c10::optional<std::vector<int64_t>> upsample_size);
  std::vector<ResnetBlock2D> resnets;
  std::vector<TemporalConvLayer> temp_convs;
  std::vector<Transformer2DModel> attentions;
  std::vector<TransformerTemporalModel> temp_attentions;
  Upsample2D upsampler{nullptr};
};
TORCH_MODULE(UpBlock3D);

/// Sinusoidal timestep embedding, computed in float32 as diffusers' get_timestep_embedding.
/// @param timesteps [B] any numeric dtype
/// @param dim       embedding width (block_out_channels[0])
/// @return          [B, dim] float32 on the timesteps' device: [cos, sin] when flip_sin_to_cos, else [sin, cos]
at::Tensor timestep_embedding(const at::Tensor& timesteps, int64_t dim, bool flip_sin_to_cos, double freq_shift);

/// Registers a UNet's stem on `unet`, the first entries of both UNets' state dicts: `conv_in` (3×3,
/// in_channels → c0) and `time_embedding` (linear_1 c0 → temb, SiLU, linear_2 temb → temb; time_proj has no
/// weights). The layers are created with `options` and returned through the references.
void register_unet_stem(torch::nn::Module& unet, int64_t in_channels, int64_t c0, int64_t temb,
                        const at::TensorOptions& options, Conv& conv_in, Linear& time_linear_1, Linear& time_linear_2);

/// The time embedding of a batch: `timestep` (0-d, [1] or [batch]) → sinusoid of width `dim` in float32 →
/// `dtype` → linear_1 → SiLU → linear_2. @return [batch, temb] on `device`.
at::Tensor unet_time_embedding(const at::Tensor& timestep, int64_t batch, const at::Device& device, int64_t dim,
                               bool flip_sin_to_cos, double freq_shift, Linear& time_linear_1, Linear& time_linear_2,
                               at::ScalarType dtype);

/// Builds the down, up and mid blocks of a UNet and registers them on `unet` as `down_blocks`, `up_blocks`
/// and `mid_block` (diffusers' order), for block_out_channels `ch` and `layers` layers per block. Down block i
/// has cross-attention when down_attention[i], up block i when up_attention[i]; `heads(o, level)` sets the
/// attention-head fields of `o` for a level (a down block index; the up blocks mirror it, the mid block is the
/// last level). Used by the UNet3D and the UNet2D alike.
void build_unet_blocks(torch::nn::Module& unet, const std::vector<int64_t>& ch, int64_t layers,
                       const std::vector<bool>& down_attention, const std::vector<bool>& up_attention,
                       int64_t downsample_padding, double mid_scale, Block3DOptions o,
                       const std::function<void(Block3DOptions&, int64_t level)>& heads,
                       std::vector<DownBlock3D>& down, MidBlock3D& mid, std::vector<UpBlock3D>& up);

/// The UNet body shared by both UNets: x through every down block (collecting skips, starting with x
/// itself), the mid block, and every up block (consuming them), with explicit upsampling sizes when the
/// latent size is not a multiple of 2^(blocks − 1).
/// @param x [N, C0, h, w] (after conv_in; N = B·F); temb [N, temb]; context [N, S, D] → [N, C0, h, w]
at::Tensor unet_body(std::vector<DownBlock3D>& down, MidBlock3D& mid, std::vector<UpBlock3D>& up, at::Tensor x,
                     const at::Tensor& temb, const at::Tensor& context, int64_t num_frames);

}  // namespace aniclipart::models
