// Convolutional blocks shared by the UNet3D and the VAE (t2v-networks.md §2.2, §4.1):
// ResnetBlock2D, TemporalConvLayer, Downsample2D, Upsample2D. Names equal the diffusers keys.
#pragma once

#include "aniclipart/models/unet3d/conv_norm.h"

namespace aniclipart::models {

/// ResnetBlock2D: h = conv1(silu(norm1 x)) [+ time_emb_proj(silu temb)]; h = conv2(silu(norm2 h));
/// out = (shortcut(x) + h) / output_scale. conv_shortcut (1×1) exists iff in != out.
struct ResnetBlock2DImpl : torch::nn::Module {
  /// temb_channels <= 0: no time embedding (VAE). groups/eps: both GroupNorms.
  ResnetBlock2DImpl(int64_t in_channels, int64_t out_channels, int64_t temb_channels, int64_t groups, double eps,
                    double output_scale, const at::TensorOptions& options);
  /// x [N, in, H, W]; temb [N, temb_channels] (undefined when temb_channels <= 0) → [N, out, H, W].
  at::Tensor forward(const at::Tensor& x, const at::Tensor& temb = {});
  GroupNorm norm1{nullptr}, norm2{nullptr};
  Conv conv1{nullptr}, conv2{nullptr}, conv_shortcut{nullptr};
  Linear time_emb_proj{nullptr};
  double output_scale_;
};
TORCH_MODULE(ResnetBlock2D);

/// TemporalConvLayer: four [GroupNorm(5-D), SiLU, (Dropout), Conv3d k(3,1,1) pad(1,0,0)] stages over the
/// frame axis and a residual. Keys conv1.{0,2}, conv{2,3,4}.{0,3}.
struct TemporalConvLayerImpl : torch::nn::Module {
  /// groups: GroupNorm groups (the UNet's norm_num_groups); eps 1e-5.
  TemporalConvLayerImpl(int64_t channels, int64_t groups, const at::TensorOptions& options);
  /// x [B·F, C, H, W] with F = num_frames (batch-major) → [B·F, C, H, W].
  at::Tensor forward(const at::Tensor& x, int64_t num_frames);
  std::vector<GroupNorm> norms;
  std::vector<Conv> convs;
};
TORCH_MODULE(TemporalConvLayer);

/// Downsample2D: `conv` 3×3 stride 2. padding > 0: symmetric padding (UNet); padding == 0: pad right and
/// bottom by one first (VAE encoder).
struct Downsample2DImpl : torch::nn::Module {
  Downsample2DImpl(int64_t channels, int64_t padding, const at::TensorOptions& options);
  /// x [N, C, H, W] → [N, C, ⌈H/2⌉, ⌈W/2⌉] (for even sizes H/2, W/2).
  at::Tensor forward(const at::Tensor& x);
  Conv conv{nullptr};
  int64_t padding_;
};
TORCH_MODULE(Downsample2D);

/// Upsample2D: nearest ×2 (or to an explicit size), then `conv` 3×3 pad 1.
struct Upsample2DImpl : torch::nn::Module {
  Upsample2DImpl(int64_t channels, const at::TensorOptions& options);
  /// x [N, C, H, W] → [N, C, 2H, 2W], or [N, C, size[0], size[1]] when `size` is given.
  at::Tensor forward(const at::Tensor& x, c10::optional<std::vector<int64_t>> size = c10::nullopt);
  Conv conv{nullptr};
};
TORCH_MODULE(Upsample2D);

}  // namespace aniclipart::models
