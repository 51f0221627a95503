// VAE building blocks: mid-block attention, mid block, down/up blocks.
#include <ATen/ATen.h>
#include <torch/nn/modules/container/modulelist.h>

#include <cmath>

#include "aniclipart/models/vae/autoencoder_kl.h"

namespace aniclipart::models {

namespace {
template <typename Holder>
void register_list(torch::nn::Module& parent, const std::string& name, const std::vector<Holder>& items) {
  torch::nn::ModuleList list;
  for (const auto& item : items) list->push_back(item.ptr());
  parent.register_module(name, list);
}
}  // namespace

VAEAttentionImpl::VAEAttentionImpl(int64_t channels, int64_t groups, const at::TensorOptions& options) {
  group_norm = register_module("group_norm", GroupNorm(groups, channels, 1e-6, options));
  to_q = register_module("to_q", Linear(channels, channels, true, options));
  to_k = register_module("to_k", Linear(channels, channels, true, options));
  to_v = register_module("to_v", Linear(channels, channels, true, options));
  out = Linear(channels, channels, true, options);
  register_module("to_out", indexed_children({{"0", out.ptr()}}));  // to_out.1 is Dropout
}

at::Tensor VAEAttentionImpl::forward(const at::Tensor& x) {
  const int64_t n = x.size(0), c = x.size(1), h = x.size(2), w = x.size(3);
  at::Tensor t = group_norm->forward(x).view({n, c, h * w}).transpose(1, 2);   // [N, H·W, C]
  at::Tensor q = to_q->forward(t).unsqueeze(1);                                // [N, 1, H·W, C]
  at::Tensor k = to_k->forward(t).unsqueeze(1);                                // [N, 1, H·W, C]
  at::Tensor v = to_v->forward(t).unsqueeze(1);                                // [N, 1, H·W, C]
  at::Tensor o = attention(q, k, v, {}, 1.0 / std::sqrt(static_cast<double>(c))).squeeze(1);  // [N, H·W, C]
  o = out->forward(o);                                                         // [N, H·W, C]
  return o.transpose(1, 2).reshape({n, c, h, w}) + x;                          // [N, C, H, W]
}

VAEMidBlockImpl::VAEMidBlockImpl(int64_t channels, int64_t groups, bool with_attention,
                                 const at::TensorOptions& options) {
  if (with_attention) attentions.emplace_back(channels, groups, options);
  for (int j = 0; j < 2; ++j) resnets.emplace_back(channels, channels, 0, groups, 1e-6, 1.0, options);
  if (with_attention) register_list(*this, "attentions", attentions);
  register_list(*this, "resnets", resnets);
}

at::Tensor VAEMidBlockImpl::forward(const at::Tensor& x) {
  at::Tensor h = resnets[0]->forward(x);                  // [N, C, H, W]
  if (!attentions.empty()) h = attentions[0]->forward(h);  // [N, C, H, W]
  return resnets[1]->forward(h);                          // [N, C, H, W]
}

VAEBlockImpl::VAEBlockImpl(int64_t in_channels, int64_t out_channels, int64_t num_layers, int64_t groups,
                           int sampler, const at::TensorOptions& options) {
  for (int64_t j = 0; j < num_layers; ++j)
    resnets.emplace_back(j == 0 ? in_channels : out_channels, out_channels, 0, groups, 1e-6, 1.0, options);
  register_list(*this, "resnets", resnets);
  if (sampler < 0) {
    downsampler = Downsample2D(out_channels, 0, options);  // pad (0,1,0,1), then 3×3 stride 2
    register_list(*this, "downsamplers", std::vector<Downsample2D>{downsampler});
  } else if (sampler > 0) {
    upsampler = Upsample2D(out_channels, options);
    register_list(*this, "upsamplers", std::vector<Upsample2D>{upsampler});
  }
}

at::Tensor VAEBlockImpl::forward(const at::Tensor& x) {
  at::Tensor h = x;
  for (auto& r : resnets) h = r->forward(h);           // [N, out, H, W]
  if (downsampler) h = downsampler->forward(h);        // [N, out, H/2, W/2]
  if (upsampler) h = upsampler->forward(h);            // [N, out, 2H, 2W]
  return h;
}

}  // namespace aniclipart::models
