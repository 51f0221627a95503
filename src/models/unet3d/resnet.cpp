#include "aniclipart/models/unet3d/resnet.h"

#include <ATen/ATen.h>

#include <string>

namespace aniclipart::models {

ResnetBlock2DImpl::ResnetBlock2DImpl(int64_t in_channels, int64_t out_channels, int64_t temb_channels, int64_t groups,
                                     double eps, double output_scale, const at::TensorOptions& options)
    : output_scale_(output_scale) {
  norm1 = register_module("norm1", GroupNorm(groups, in_channels, eps, options));
  conv1 = register_module("conv1", conv2d(in_channels, out_channels, 3, 1, 1, options));
  if (temb_channels > 0) time_emb_proj = register_module("time_emb_proj", Linear(temb_channels, out_channels, true, options));
  norm2 = register_module("norm2", GroupNorm(groups, out_channels, eps, options));
  conv2 = register_module("conv2", conv2d(out_channels, out_channels, 3, 1, 1, options));
  if (in_channels != out_channels)
    conv_shortcut = register_module("conv_shortcut", conv2d(in_channels, out_channels, 1, 1, 0, options));
}

at::Tensor ResnetBlock2DImpl::forward(const at::Tensor& x, const at::Tensor& temb) {
  at::Tensor h = conv1->forward(at::silu(norm1->forward(x)));                         // [N, out, H, W]
  if (time_emb_proj) {
    at::Tensor t = time_emb_proj->forward(at::silu(temb));                            // [N, out]
    h = h + t.unsqueeze(-1).unsqueeze(-1);                                            // [N, out, H, W]
  }
  h = conv2->forward(at::silu(norm2->forward(h)));                                    // [N, out, H, W]
  at::Tensor skip = conv_shortcut ? conv_shortcut->forward(x) : x;                    // [N, out, H, W]
  at::Tensor out = skip + h;                                                          // [N, out, H, W]
  return output_scale_ == 1.0 ? out : out / output_scale_;
}

TemporalConvLayerImpl::TemporalConvLayerImpl(int64_t channels, int64_t groups, const at::TensorOptions& options) {
  for (int stage = 1; stage <= 4; ++stage) {
    GroupNorm norm(groups, channels, 1e-5, options);
    Conv conv(channels, channels, std::vector<int64_t>{3, 1, 1}, std::vector<int64_t>{1, 1, 1},
              std::vector<int64_t>{1, 0, 0}, options);
    // conv1 = [GroupNorm, SiLU, Conv3d]; conv2..4 = [GroupNorm, SiLU, Dropout, Conv3d].
    const std::string conv_index = stage == 1 ? "2" : "3";
    register_module("conv" + std::to_string(stage), indexed_children({{"0", norm.ptr()}, {conv_index, conv.ptr()}}));
    norms.push_back(norm);
    convs.push_back(conv);
  }
}

at::Tensor TemporalConvLayerImpl::forward(const at::Tensor& x, int64_t num_frames) {
  const int64_t bf = x.size(0), c = x.size(1), hh = x.size(2), ww = x.size(3);
  const int64_t b = bf / num_frames;
  at::Tensor h = x.view({b, num_frames, c, hh, ww}).permute({0, 2, 1, 3, 4});       // [B, C, F, H, W]
  const at::Tensor identity = h;
  for (size_t i = 0; i < convs.size(); ++i) {
    h = convs[i]->forward(at::silu(norms[i]->forward(h)));                           // [B, C, F, H, W]
  }
  h = identity + h;                                                                  // [B, C, F, H, W]
  return h.permute({0, 2, 1, 3, 4}).reshape({bf, c, hh, ww});                        // [B·F, C, H, W]
}

Downsample2DImpl::Downsample2DImpl(int64_t channels, int64_t padding, const at::TensorOptions& options)
    : padding_(padding) {
  conv = register_module("conv", conv2d(channels, channels, 3, 2, padding, options));
}

at::Tensor Downsample2DImpl::forward(const at::Tensor& x) {
  if (padding_ == 0) return conv->forward(at::constant_pad_nd(x, {0, 1, 0, 1}, 0));  // [N, C, H/2, W/2]
  return conv->forward(x);                                                           // [N, C, H/2, W/2]
}

Upsample2DImpl::Upsample2DImpl(int64_t channels, const at::TensorOptions& options) {
  conv = register_module("conv", conv2d(channels, channels, 3, 1, 1, options));
}

at::Tensor Upsample2DImpl::forward(const at::Tensor& x, c10::optional<std::vector<int64_t>> size) {
  // Nearest upsampling of bfloat16 is not supported everywhere in older LibTorch: go through float32.
  const bool via_float = x.scalar_type() == at::kBFloat16;
  at::Tensor in = via_float ? x.to(at::kFloat) : x;
  std::vector<int64_t> out_size = size ? *size : std::vector<int64_t>{2 * x.size(2), 2 * x.size(3)};
  at::Tensor up = at::upsample_nearest2d(in, out_size);                              // [N, C, 2H, 2W]
  if (via_float) up = up.to(x.scalar_type());
  return conv->forward(up);                                                          // [N, C, 2H, 2W]
}

}  // namespace aniclipart::models
