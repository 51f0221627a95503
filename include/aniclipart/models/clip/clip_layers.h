// The transformer pieces shared by the CLIP text tower, the CLIP vision tower, X-CLIP and its MIT:
// modules named exactly as transformers' CLIPAttention / CLIPMLP / CLIPEncoderLayer / CLIPEncoder, so
// state-dict keys match the checkpoints ("encoder.layers.0.self_attn.q_proj.weight", ...).
#pragma once

#include <torch/nn/modules/container/modulelist.h>

#include "aniclipart/models/nn/layers.h"

namespace aniclipart::models {

/// Sizes of one pre-LN transformer layer.
struct CLIPLayerDims {
  int64_t hidden = 512;
  int64_t intermediate = 2048;
  int64_t heads = 8;
  double eps = 1e-5;
  Activation act = Activation::QuickGelu;
};

/// Multi-head self-attention: k_proj, v_proj, q_proj, out_proj (all [D, D] with bias; registration order as
/// in transformers, so named_parameters() lists them in the manifests' order).
class CLIPAttentionImpl : public torch::nn::Module {
 public:
  CLIPAttentionImpl(int64_t dim, int64_t heads, const at::TensorOptions& opts);
  /// x [B, L, D], bias additive mask broadcastable to [B, H, L, L] or undefined → [B, L, D]
  at::Tensor forward(const at::Tensor& x, const at::Tensor& bias = {});
  Linear k_proj{nullptr}, v_proj{nullptr}, q_proj{nullptr}, out_proj{nullptr};
  int64_t heads;
};
TORCH_MODULE(CLIPAttention);

/// fc1 [I, D] → activation → fc2 [D, I].
class CLIPMLPImpl : public torch::nn::Module {
 public:
  CLIPMLPImpl(const CLIPLayerDims& d, const at::TensorOptions& opts);
  /// x [..., D] → [..., D]
  at::Tensor forward(const at::Tensor& x);
  Linear fc1{nullptr}, fc2{nullptr};
  Activation act;
};
TORCH_MODULE(CLIPMLP);

/// x += self_attn(layer_norm1(x)); x += mlp(layer_norm2(x)).
class CLIPEncoderLayerImpl : public torch::nn::Module {
 public:
  CLIPEncoderLayerImpl(const CLIPLayerDims& d, const at::TensorOptions& opts);
  /// x [B, L, D], bias as CLIPAttention → [B, L, D]
  at::Tensor forward(const at::Tensor& x, const at::Tensor& bias = {});
  CLIPAttention self_attn{nullptr};
  LayerNorm layer_norm1{nullptr};
  CLIPMLP mlp{nullptr};
  LayerNorm layer_norm2{nullptr};
};
TORCH_MODULE(CLIPEncoderLayer);

/// `layers.{0..n-1}`: a stack of CLIPEncoderLayer.
class CLIPEncoderImpl : public torch::nn::Module {
 public:
  CLIPEncoderImpl(const CLIPLayerDims& d, int64_t num_layers, const at::TensorOptions& opts);
  /// x [B, L, D] → [B, L, D]
  at::Tensor forward(const at::Tensor& x, const at::Tensor& bias = {});
  torch::nn::ModuleList layers;
};
TORCH_MODULE(CLIPEncoder);

/// Additive causal mask [1, 1, L, L] in `opts`' dtype/device: 0 on and below the diagonal, the dtype's lowest
/// value above it. With `attention_mask` [B, L] (1 keep, 0 pad) also masks padded keys → [B, 1, L, L].
at::Tensor causal_attention_bias(int64_t L, const at::TensorOptions& opts, const at::Tensor& attention_mask = {});

/// Additive padding mask [B, 1, 1, L] from attention_mask [B, L] (1 keep, 0 pad) in `opts`' dtype/device.
at::Tensor padding_attention_bias(const at::Tensor& attention_mask, const at::TensorOptions& opts);

}  // namespace aniclipart::models
