// Multi-head attention, the GEGLU feed-forward and diffusers' BasicTransformerBlock
// (t2v-networks.md §2.2). Module names equal the diffusers state-dict keys: `to_q`, `to_k`, `to_v`,
// `to_out.0`, `ff.net.0.proj`, `ff.net.2`, `norm1..3`, `attn1`, `attn2`.
#pragma once

#include "aniclipart/models/unet3d/conv_norm.h"

namespace aniclipart::models {

/// diffusers `Attention` (AttnProcessor): `heads` heads of `dim_head` channels.
struct AttentionImpl : torch::nn::Module {
  /// query_dim: channels of x; context_dim: channels of the context (= query_dim for self-attention).
  /// qkv_bias: whether to_q/to_k/to_v carry a bias (UNet: no, VAE: yes); to_out.0 always has one.
  /// Scale 1/√dim_head; the softmax runs in float32 for fp16/bf16 (nn/layers.h attention()).
  AttentionImpl(int64_t query_dim, int64_t context_dim, int64_t heads, int64_t dim_head, bool qkv_bias,
                const at::TensorOptions& options);
  /// x [N, L, query_dim]; context [N, S, context_dim] or undefined (self-attention) → [N, L, query_dim].
  at::Tensor forward(const at::Tensor& x, const at::Tensor& context = {});
  Linear to_q{nullptr}, to_k{nullptr}, to_v{nullptr}, out{nullptr};  // out is registered as to_out.0
  int64_t heads_;
};
TORCH_MODULE(Attention);

/// GEGLU feed-forward: net.0.proj Linear d→2·inner, value·gelu(gate) (value = first half), net.2 Linear inner→d.
struct FeedForwardImpl : torch::nn::Module {
  FeedForwardImpl(int64_t dim, int64_t inner_dim, const at::TensorOptions& options);
  /// x [..., dim] → [..., dim].
  at::Tensor forward(const at::Tensor& x);
  Linear proj{nullptr};  // net.0.proj
  Linear out{nullptr};   // net.2 (net.1 is a parameter-free Dropout)
};
TORCH_MODULE(FeedForward);

/// BasicTransformerBlock: x += attn1(norm1 x); x += attn2(norm2 x, ctx); x += ff(norm3 x).
/// LayerNorms eps 1e-5; attention without q/k/v bias; FF inner = 4·dim.
struct BasicTransformerBlockImpl : torch::nn::Module {
  /// cross_dim > 0: attn2 is cross-attention over a context of that width (spatial blocks);
  /// cross_dim <= 0: attn2 is a second self-attention (temporal blocks, double_self_attention).
  BasicTransformerBlockImpl(int64_t dim, int64_t heads, int64_t dim_head, int64_t cross_dim,
                            const at::TensorOptions& options);
  /// x [N, L, dim]; context [N, S, cross_dim] (required iff cross_dim > 0) → [N, L, dim].
  at::Tensor forward(const at::Tensor& x, const at::Tensor& context = {});
  LayerNorm norm1{nullptr}, norm2{nullptr}, norm3{nullptr};
  Attention attn1{nullptr}, attn2{nullptr};
  FeedForward ff{nullptr};
  bool cross_;
};
TORCH_MODULE(BasicTransformerBlock);

}  // namespace aniclipart::models
