// UNet3DConditionModel (diffusers; ModelScope text-to-video-ms-1.7b, ZeroScope): the ε-predicting video
// UNet, built from its config.json. Parameter names equal the checkpoint keys exactly
// (`down_blocks.0.attentions.0.transformer_blocks.0.attn1.to_q.weight`, …), so a diffusers
// safetensors file loads with no renaming. See t2v-networks.md §2.
#pragma once

#include <vector>

#include "aniclipart/models/unet3d/blocks.h"
#include "aniclipart/models/unet3d/unet3d_config.h"

namespace aniclipart::models {

struct UNet3DConditionModelImpl : torch::nn::Module {
  /// Builds the module tree of `config` with parameters created uninitialised with `options`
  /// (dtype/device; the `meta` device gives a shape-only model). Load weights afterwards.
  UNet3DConditionModelImpl(const UNet3DConfig& config, const at::TensorOptions& options = {});

  /// ε prediction.
  /// @param sample                [B, in_channels, F, h, w] (model dtype and device)
  /// @param timestep              int64 (or float) 0-d, [1] or [B]
  /// @param encoder_hidden_states [B, S, cross_attention_dim] (model dtype and device)
  /// @return                      [B, out_channels, F, h, w]
  at::Tensor forward(const at::Tensor& sample, const at::Tensor& timestep, const at::Tensor& encoder_hidden_states);

  UNet3DConfig config;
  Conv conv_in{nullptr}, conv_out{nullptr};
  Linear time_linear_1{nullptr}, time_linear_2{nullptr};  // time_embedding.linear_1/2
  TransformerTemporalModel transformer_in{nullptr};
  std::vector<DownBlock3D> down_blocks;
  MidBlock3D mid_block{nullptr};
  std::vector<UpBlock3D> up_blocks;
  GroupNorm conv_norm_out{nullptr};
};
TORCH_MODULE(UNet3DConditionModel);

/// Loads a UNet3D from a diffusers folder (`dir`/config.json + diffusion_pytorch_model[.variant].safetensors),
/// strictly: every missing, unexpected or mis-shaped key is reported in one Error(BadInput). Weights are
/// converted to options.dtype on options.device. The module is returned in eval mode.
UNet3DConditionModel load_unet3d(const std::string& dir, const ModelOptions& options = {},
                                 const std::string& variant = "");

}  // namespace aniclipart::models
