// CLIPAttention, CLIPMLP, CLIPEncoderLayer, CLIPEncoder and the attention masks.
#include "aniclipart/models/clip/clip_layers.h"

#include <ATen/ATen.h>

#include <cmath>

namespace aniclipart::models {

CLIPAttentionImpl::CLIPAttentionImpl(int64_t dim, int64_t heads_, const at::TensorOptions& opts) : heads(heads_) {
  k_proj = register_module("k_proj", Linear(dim, dim, true, opts));
  v_proj = register_module("v_proj", Linear(dim, dim, true, opts));
  q_proj = register_module("q_proj", Linear(dim, dim, true, opts));
  out_proj = register_module("out_proj", Linear(dim, dim, true, opts));
}

at::Tensor CLIPAttentionImpl::forward(const at::Tensor& x, const at::Tensor& bias) {
  const int64_t B = x.size(0), L = x.size(1), D = x.size(2), d = D / heads;
  auto split = [&](const at::Tensor& t) { return t.view({B, L, heads, d}).transpose(1, 2); };  // [B, H, L, d]
  const at::Tensor q = split(q_proj->forward(x));                                                // [B, H, L, d]
  const at::Tensor k = split(k_proj->forward(x));                                                // [B, H, L, d]
  const at::Tensor v = split(v_proj->forward(x));                                                // [B, H, L, d]
  const at::Tensor o = attention(q, k, v, bias, 1.0 / std::sqrt(static_cast<double>(d)));      // [B, H, L, d]
  return out_proj->forward(o.transpose(1, 2).reshape({B, L, D}));                               // [B, L, D]
}

CLIPMLPImpl::CLIPMLPImpl(const CLIPLayerDims& d, const at::TensorOptions& opts) : act(d.act) {
  fc1 = register_module("fc1", Linear(d.hidden, d.intermediate, true, opts));
  fc2 = register_module("fc2", Linear(d.intermediate, d.hidden, true, opts));
}

at::Tensor CLIPMLPImpl::forward(const at::Tensor& x) {
  return fc2->forward(apply_activation(fc1->forward(x), act));  // [..., D] → [..., I] → [..., D]
}

CLIPEncoderLayerImpl::CLIPEncoderLayerImpl(const CLIPLayerDims& d, const at::TensorOptions& opts) {
  self_attn = register_module("self_attn", CLIPAttention(d.hidden, d.heads, opts));
  layer_norm1 = register_module("layer_norm1", LayerNorm(d.hidden, d.eps, opts));
  mlp = register_module("mlp", CLIPMLP(d, opts));
  layer_norm2 = register_module("layer_norm2", LayerNorm(d.hidden, d.eps, opts));
}

at::Tensor CLIPEncoderLayerImpl::forward(const at::Tensor& x, const at::Tensor& bias) {
  at::Tensor h = x + self_attn->forward(layer_norm1->forward(x), bias);  // [B, L, D]
  return h + mlp->forward(layer_norm2->forward(h));                      // [B, L, D]
}

CLIPEncoderImpl::CLIPEncoderImpl(const CLIPLayerDims& d, int64_t num_layers, const at::TensorOptions& opts) {
  layers = register_module("layers", torch::nn::ModuleList());
  for (int64_t i = 0; i < num_layers; ++i) layers->push_back(CLIPEncoderLayer(d, opts));
}

at::Tensor CLIPEncoderImpl::forward(const at::Tensor& x, const at::Tensor& bias) {
  at::Tensor h = x;                                                            // [B, L, D]
  for (const auto& layer : *layers) h = layer->as<CLIPEncoderLayerImpl>()->forward(h, bias);  // [B, L, D]
  return h;
}

namespace {
double lowest(at::ScalarType t) {
  switch (t) {
    case at::kHalf: return -65504.0;
    case at::kBFloat16: return -3.3895313892515355e38;
    case at::kFloat: return static_cast<double>(std::numeric_limits<float>::lowest());
    default: return std::numeric_limits<double>::lowest();
  }
}
}  // namespace

at::Tensor causal_attention_bias(int64_t L, const at::TensorOptions& opts, const at::Tensor& attention_mask) {
  at::Tensor bias = at::full({L, L}, lowest(opts.dtype().toScalarType()), opts).triu(1).view({1, 1, L, L});  // [1,1,L,L]
  if (!attention_mask.defined()) return bias;
  const at::Tensor pad = attention_mask.to(opts.device()).eq(0).view({attention_mask.size(0), 1, 1, L});   // [B,1,1,L]
  return bias.masked_fill(pad, lowest(opts.dtype().toScalarType()));                                       // [B,1,L,L]
}

at::Tensor padding_attention_bias(const at::Tensor& attention_mask, const at::TensorOptions& opts) {
  const int64_t B = attention_mask.size(0), L = attention_mask.size(1);
  const at::Tensor pad = attention_mask.to(opts.device()).eq(0).view({B, 1, 1, L});        // [B,1,1,L]
  return at::zeros({B, 1, 1, L}, opts).masked_fill(pad, lowest(opts.dtype().toScalarType()));  // [B,1,1,L]
}

}  // namespace aniclipart::models
