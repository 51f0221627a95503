#include "aniclipart/models/unet3d/transformer.h"

#include <ATen/ATen.h>

#include <torch/nn/modules/container/modulelist.h>

namespace aniclipart::models {

namespace {
std::shared_ptr<torch::nn::Module> single_block_list(const BasicTransformerBlock& block) {
  torch::nn::ModuleList list;
  list->push_back(block.ptr());
  return list.ptr();
}
}  // namespace

Transformer2DModelImpl::Transformer2DModelImpl(int64_t channels, int64_t heads, int64_t dim_head, int64_t cross_dim,
                                               int64_t groups, const at::TensorOptions& options,
                                               bool linear_projection) {
  const int64_t inner = heads * dim_head;
  norm = register_module("norm", GroupNorm(groups, channels, 1e-6, options));
  if (linear_projection) proj_in = register_module("proj_in", Linear(channels, inner, true, options));
  else proj_in_conv = register_module("proj_in", conv2d(channels, inner, 1, 1, 0, options));
  block = BasicTransformerBlock(inner, heads, dim_head, cross_dim, options);
  register_module("transformer_blocks", single_block_list(block));
  if (linear_projection) proj_out = register_module("proj_out", Linear(inner, channels, true, options));
  else proj_out_conv = register_module("proj_out", conv2d(inner, channels, 1, 1, 0, options));
}

at::Tensor Transformer2DModelImpl::forward(const at::Tensor& x, const at::Tensor& context) {
  const int64_t n = x.size(0), hh = x.size(2), ww = x.size(3);
  at::Tensor h = norm->forward(x);                                               // [N, C, H, W]
  if (proj_in_conv) h = proj_in_conv->forward(h);                                // [N, inner, H, W]
  const int64_t c = h.size(1);
  h = h.permute({0, 2, 3, 1}).reshape({n, hh * ww, c});                          // [N, H·W, C or inner]
  if (proj_in) h = proj_in->forward(h);                                          // [N, H·W, inner]
  h = block->forward(h, context);                                                // [N, H·W, inner]
  if (proj_out) h = proj_out->forward(h);                                        // [N, H·W, C]
  h = h.reshape({n, hh, ww, h.size(2)}).permute({0, 3, 1, 2});                   // [N, C or inner, H, W]
  if (proj_out_conv) h = proj_out_conv->forward(h.contiguous());                 // [N, C, H, W]
  return h + x;                                                                  // [N, C, H, W]
}

TransformerTemporalModelImpl::TransformerTemporalModelImpl(int64_t channels, int64_t heads, int64_t dim_head,
                                                           int64_t groups, const at::TensorOptions& options) {
  const int64_t inner = heads * dim_head;
  norm = register_module("norm", GroupNorm(groups, channels, 1e-6, options));
  proj_in = register_module("proj_in", Linear(channels, inner, true, options));
  block = BasicTransformerBlock(inner, heads, dim_head, 0, options);
  register_module("transformer_blocks", single_block_list(block));
  proj_out = register_module("proj_out", Linear(inner, channels, true, options));
}

at::Tensor TransformerTemporalModelImpl::forward(const at::Tensor& x, int64_t num_frames) {
  const int64_t bf = x.size(0), c = x.size(1), hh = x.size(2), ww = x.size(3);
  const int64_t b = bf / num_frames;
  at::Tensor h = x.view({b, num_frames, c, hh, ww}).permute({0, 2, 1, 3, 4});    // [B, C, F, H, W]
  h = norm->forward(h);                                                          // [B, C, F, H, W]
  h = h.permute({0, 3, 4, 2, 1}).reshape({b * hh * ww, num_frames, c});          // [B·H·W, F, C]
  h = proj_in->forward(h);                                                       // [B·H·W, F, inner]
  h = block->forward(h);                                                         // [B·H·W, F, inner]
  h = proj_out->forward(h);                                                      // [B·H·W, F, C]
  h = h.view({b, hh, ww, num_frames, c}).permute({0, 3, 4, 1, 2});               // [B, F, C, H, W]
  return h.reshape({bf, c, hh, ww}) + x;                                         // [B·F, C, H, W]
}

}  // namespace aniclipart::models
