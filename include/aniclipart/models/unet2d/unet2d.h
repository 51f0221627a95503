// UNet2DConditionModel (diffusers; Stable Diffusion 1.x): the ε-predicting image UNet, built from its
// config.json out of the same resnet, transformer, down/up-sampling and timestep-embedding blocks as
// the UNet3D (models/unet3d/blocks.h with Block3DOptions::temporal false). Parameter names equal the
// checkpoint keys exactly, so a diffusers safetensors file loads with no renaming.
#pragma once

#include "aniclipart/models/unet2d/unet2d_config.h"
#include "aniclipart/models/unet3d/blocks.h"

namespace aniclipart::models {

struct UNet2DConditionModelImpl : torch::nn::Module {
  /// Builds the module tree of `config` with parameters created uninitialised with `options`
  /// (dtype/device; the `meta` device gives a shape-only model). Load weights afterwards.
  UNet2DConditionModelImpl(const UNet2DConfig& config, const at::TensorOptions& options = {});

  /// ε prediction.
  /// @param sample                [B, in_channels, h, w] (model dtype and device)
  /// @param timestep              int64 (or float) 0-d, [1] or [B]
  /// @param encoder_hidden_states [B, S, cross_attention_dim] (model dtype and device)
  /// @return                      [B, out_channels, h, w] in the model dtype
  at::Tensor forward(const at::Tensor& sample, const at::Tensor& timestep, const at::Tensor& encoder_hidden_states);

  UNet2DConfig config;
  Conv conv_in{nullptr}, conv_out{nullptr};
  Linear time_linear_1{nullptr}, time_linear_2{nullptr};  // time_embedding.linear_1/2
  std::vector<DownBlock3D> down_blocks;                    // 2-D blocks (no temporal layers)
  MidBlock3D mid_block{nullptr};
  std::vector<UpBlock3D> up_blocks;
  GroupNorm conv_norm_out{nullptr};
};
TORCH_MODULE(UNet2DConditionModel);

/// Loads a UNet2D from a diffusers folder (`dir`/config.json + diffusion_pytorch_model[.variant].safetensors),
/// strictly: every missing, unexpected or mis-shaped key is reported in one Error(BadInput). Weights are
/// converted to options.dtype on options.device. The module is returned in eval mode.
UNet2DConditionModel load_unet2d(const std::string& dir, const ModelOptions& options = {},
                                 const std::string& variant = "");

}  // namespace aniclipart::models
