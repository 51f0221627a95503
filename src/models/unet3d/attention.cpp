#include "aniclipart/models/unet3d/attention.h"

#include <ATen/ATen.h>

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::models {

AttentionImpl::AttentionImpl(int64_t query_dim, int64_t context_dim, int64_t heads, int64_t dim_head, bool qkv_bias,
                             const at::TensorOptions& options)
    : heads_(heads) {
  ANICLIPART_CHECK(heads > 0 && dim_head > 0, "heads and dim_head must be positive, got ", heads, ", ", dim_head);
  const int64_t inner = heads * dim_head;
  to_q = register_module("to_q", Linear(query_dim, inner, qkv_bias, options));
  to_k = register_module("to_k", Linear(context_dim, inner, qkv_bias, options));
  to_v = register_module("to_v", Linear(context_dim, inner, qkv_bias, options));
  out = Linear(inner, query_dim, true, options);
  register_module("to_out", indexed_children({{"0", out.ptr()}}));  // to_out.1 is Dropout
}

at::Tensor AttentionImpl::forward(const at::Tensor& x, const at::Tensor& context) {
  const at::Tensor& ctx = context.defined() ? context : x;
  const int64_t n = x.size(0), l = x.size(1), s = ctx.size(1);
  at::Tensor q = to_q->forward(x);                                         // [N, L, h·d]
  at::Tensor k = to_k->forward(ctx);                                       // [N, S, h·d]
  at::Tensor v = to_v->forward(ctx);                                       // [N, S, h·d]
  const int64_t d = q.size(2) / heads_;
  q = q.view({n, l, heads_, d}).transpose(1, 2);                           // [N, h, L, d]
  k = k.view({n, s, heads_, d}).transpose(1, 2);                           // [N, h, S, d]
  v = v.view({n, s, heads_, d}).transpose(1, 2);                           // [N, h, S, d]
  at::Tensor o = attention(q, k, v, {}, 1.0 / std::sqrt(static_cast<double>(d)));  // [N, h, L, d]
  o = o.transpose(1, 2).reshape({n, l, heads_ * d});                       // [N, L, h·d]
  return out->forward(o);                                                  // [N, L, query_dim]
}

FeedForwardImpl::FeedForwardImpl(int64_t dim, int64_t inner_dim, const at::TensorOptions& options) {
  proj = Linear(dim, 2 * inner_dim, true, options);
  out = Linear(inner_dim, dim, true, options);
  auto geglu = indexed_children({{"proj", proj.ptr()}});
  register_module("net", indexed_children({{"0", geglu}, {"2", out.ptr()}}));  // net.1 is Dropout
}

at::Tensor FeedForwardImpl::forward(const at::Tensor& x) {
  at::Tensor h = proj->forward(x);                  // [..., 2·inner]
  auto parts = h.chunk(2, -1);                      // value, gate: [..., inner] each
  return out->forward(parts[0] * at::gelu(parts[1]));  // [..., dim]
}

BasicTransformerBlockImpl::BasicTransformerBlockImpl(int64_t dim, int64_t heads, int64_t dim_head, int64_t cross_dim,
                                                     const at::TensorOptions& options)
    : cross_(cross_dim > 0) {
  norm1 = register_module("norm1", LayerNorm(dim, 1e-5, options));
  attn1 = register_module("attn1", Attention(dim, dim, heads, dim_head, false, options));
  norm2 = register_module("norm2", LayerNorm(dim, 1e-5, options));
  attn2 = register_module("attn2", Attention(dim, cross_ ? cross_dim : dim, heads, dim_head, false, options));
  norm3 = register_module("norm3", LayerNorm(dim, 1e-5, options));
  ff = register_module("ff", FeedForward(dim, 4 * dim, options));
}

at::Tensor BasicTransformerBlockImpl::forward(const at::Tensor& x, const at::Tensor& context) {
  ANICLIPART_CHECK(!cross_ || context.defined(), "a cross-attention block needs a context");
  at::Tensor h = x + attn1->forward(norm1->forward(x));                                 // [N, L, dim]
  at::Tensor n2 = norm2->forward(h);                                                    // [N, L, dim]
  h = h + attn2->forward(n2, cross_ ? context : at::Tensor());                          // [N, L, dim]
  return h + ff->forward(norm3->forward(h));                                            // [N, L, dim]
}

}  // namespace aniclipart::models
