// AutoencoderKL: encoder (with optional activation checkpointing), decoder, posterior, loading.
#include "aniclipart/models/vae/autoencoder_kl.h"

#include <ATen/ATen.h>
#include <torch/csrc/autograd/custom_function.h>
#include <torch/csrc/autograd/autograd.h>
#include <torch/nn/modules/container/modulelist.h>

#include <functional>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/weights.h"

namespace aniclipart::models {

namespace {

template <typename Holder>
void register_list(torch::nn::Module& parent, const std::string& name, const std::vector<Holder>& items) {
  torch::nn::ModuleList list;
  for (const auto& item : items) list->push_back(item.ptr());
  parent.register_module(name, list);
}

// Activation checkpointing: forward runs `segment` without recording a graph and keeps only its input;
// backward re-runs it with grad enabled and differentiates w.r.t. the input and the segment's parameters.
// The segment (a std::function owned by the caller for the duration of the backward) is passed by address.
using Segment = VAEEncoderImpl::Segment;

struct CheckpointFunction : torch::autograd::Function<CheckpointFunction> {
  static at::Tensor forward(torch::autograd::AutogradContext* ctx, int64_t segment_address, const at::Tensor& x,
                            at::TensorList params) {
    ctx->saved_data["segment"] = segment_address;
    ctx->save_for_backward({x});
    ctx->saved_data["num_params"] = static_cast<int64_t>(params.size());
    ctx->saved_data["params"] = std::vector<at::Tensor>(params.begin(), params.end());
    at::NoGradGuard no_grad;
    return (*reinterpret_cast<const Segment*>(segment_address))(x);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad_out) {
    auto* segment = reinterpret_cast<const Segment*>(ctx->saved_data["segment"].toInt());
    const at::Tensor x = ctx->get_saved_variables()[0].detach().requires_grad_(true);
    const std::vector<at::Tensor> params = ctx->saved_data["params"].toTensorVector();
    at::Tensor y;
    {
      at::AutoGradMode grad_on(true);
      y = (*segment)(x);
    }
    std::vector<at::Tensor> inputs{x};
    inputs.insert(inputs.end(), params.begin(), params.end());
    auto grads = torch::autograd::grad({y}, inputs, {grad_out[0]}, /*retain_graph=*/false, /*create_graph=*/false,
                                       /*allow_unused=*/true);
    torch::autograd::variable_list result{at::Tensor()};  // no gradient for the segment address
    result.insert(result.end(), grads.begin(), grads.end());
    return result;
  }
};

// Runs `segment` on x, checkpointed when gradients are wanted for x or the module's parameters.
// `segment` must stay alive until the backward has run (the encoder owns its segments).
at::Tensor run_checkpointed(torch::nn::Module& module, const Segment& segment, const at::Tensor& x) {
  std::vector<at::Tensor> params;
  bool needs_grad = x.requires_grad();
  for (const auto& p : module.parameters(true)) {
    if (p.requires_grad()) {
      params.push_back(p);
      needs_grad = true;
    }
  }
  if (!needs_grad || !at::GradMode::is_enabled()) return segment(x);
  const auto address = reinterpret_cast<int64_t>(&segment);
  return CheckpointFunction::apply(address, x, at::TensorList(params));
}

}  // namespace

VAEEncoderImpl::VAEEncoderImpl(const VAEConfig& c, const at::TensorOptions& options) {
  const auto& ch = c.block_out_channels;
  const int64_t nb = static_cast<int64_t>(ch.size());
  conv_in = register_module("conv_in", conv2d(c.in_channels, ch[0], 3, 1, 1, options));
  int64_t out = ch[0];
  for (int64_t i = 0; i < nb; ++i) {
    const int64_t in = out;
    out = ch[i];
    down_blocks.emplace_back(in, out, c.layers_per_block, c.norm_num_groups, i == nb - 1 ? 0 : -1, options);
  }
  register_list(*this, "down_blocks", down_blocks);
  mid_block = register_module("mid_block", VAEMidBlock(ch[nb - 1], c.norm_num_groups, c.mid_block_add_attention, options));
  conv_norm_out = register_module("conv_norm_out", GroupNorm(c.norm_num_groups, ch[nb - 1], 1e-6, options));
  conv_out = register_module("conv_out", conv2d(ch[nb - 1], 2 * c.latent_channels, 3, 1, 1, options));
  // Checkpoint segments: each down block, then the mid block (raw pointers: the encoder owns them).
  for (auto& block : down_blocks) {
    VAEBlockImpl* b = block.get();
    segments_.push_back([b](const at::Tensor& t) { return b->forward(t); });
  }
  VAEMidBlockImpl* m = mid_block.get();
  segments_.push_back([m](const at::Tensor& t) { return m->forward(t); });
}

at::Tensor VAEEncoderImpl::forward(const at::Tensor& x) {
  at::Tensor h = conv_in->forward(x);                                              // [N, C0, H, W]
  for (size_t i = 0; i < down_blocks.size(); ++i) {
    h = checkpointing ? run_checkpointed(*down_blocks[i], segments_[i], h)
                      : down_blocks[i]->forward(h);                                // [N, Ci, H', W']
  }
  h = checkpointing ? run_checkpointed(*mid_block, segments_.back(), h)
                    : mid_block->forward(h);                                       // [N, Cn, h, w]
  return conv_out->forward(at::silu(conv_norm_out->forward(h)));                   // [N, 2·latent, h, w]
}

VAEDecoderImpl::VAEDecoderImpl(const VAEConfig& c, const at::TensorOptions& options) {
  const auto& ch = c.block_out_channels;
  const int64_t nb = static_cast<int64_t>(ch.size());
  conv_in = register_module("conv_in", conv2d(c.latent_channels, ch[nb - 1], 3, 1, 1, options));
  int64_t out = ch[nb - 1];
  for (int64_t i = 0; i < nb; ++i) {
    const int64_t prev = out;
    out = ch[nb - 1 - i];
    up_blocks.emplace_back(prev, out, c.layers_per_block + 1, c.norm_num_groups, i == nb - 1 ? 0 : 1, options);
  }
  register_list(*this, "up_blocks", up_blocks);
  mid_block = register_module("mid_block", VAEMidBlock(ch[nb - 1], c.norm_num_groups, c.mid_block_add_attention, options));
  conv_norm_out = register_module("conv_norm_out", GroupNorm(c.norm_num_groups, ch[0], 1e-6, options));
  conv_out = register_module("conv_out", conv2d(ch[0], c.out_channels, 3, 1, 1, options));
}

at::Tensor VAEDecoderImpl::forward(const at::Tensor& z) {
  at::Tensor h = conv_in->forward(z);                                              // [N, Cn, h, w]
  h = mid_block->forward(h);                                                       // [N, Cn, h, w]
  for (auto& block : up_blocks) h = block->forward(h);                             // [N, Ci, h', w']
  return conv_out->forward(at::silu(conv_norm_out->forward(h)));                   // [N, out, H, W]
}

at::Tensor LatentDistribution::std() const { return at::exp(0.5 * logvar); }

at::Tensor LatentDistribution::sample(c10::optional<at::Generator> generator) const {
  const at::Tensor eps = at::randn(mean.sizes(), generator, mean.options());        // [N, latent, h, w]
  return mean + std() * eps;                                                       // [N, latent, h, w]
}

AutoencoderKLImpl::AutoencoderKLImpl(const VAEConfig& cfg, const at::TensorOptions& options) : config(cfg) {
  encoder = register_module("encoder", VAEEncoder(config, options));
  decoder = register_module("decoder", VAEDecoder(config, options));
  if (config.use_quant_conv)
    quant_conv = register_module("quant_conv", conv2d(2 * config.latent_channels, 2 * config.latent_channels, 1, 1, 0, options));
  if (config.use_post_quant_conv)
    post_quant_conv = register_module("post_quant_conv", conv2d(config.latent_channels, config.latent_channels, 1, 1, 0, options));
}

LatentDistribution AutoencoderKLImpl::encode(const at::Tensor& image) {
  ANICLIPART_CHECK(image.dim() == 4 && image.size(1) == config.in_channels, "image must have shape [N, ",
                   config.in_channels, ", H, W], got ", image.sizes());
  at::Tensor moments = encoder->forward(image);                                    // [N, 2·latent, h, w]
  if (quant_conv) moments = quant_conv->forward(moments);                          // [N, 2·latent, h, w]
  auto parts = moments.chunk(2, 1);                                                // 2 × [N, latent, h, w]
  return LatentDistribution{parts[0], at::clamp(parts[1], -30.0, 20.0)};
}

at::Tensor AutoencoderKLImpl::decode(const at::Tensor& z) {
  ANICLIPART_CHECK(z.dim() == 4 && z.size(1) == config.latent_channels, "z must have shape [N, ",
                   config.latent_channels, ", h, w], got ", z.sizes());
  at::Tensor h = post_quant_conv ? post_quant_conv->forward(z) : z;                // [N, latent, h, w]
  return decoder->forward(h);                                                      // [N, out, h·f, w·f]
}

std::string vae_legacy_key_alias(const std::string& key) {
  static const std::string marker = "mid_block.attentions.0.";
  const size_t at_pos = key.find(marker);
  if (at_pos == std::string::npos) return key;
  const size_t start = at_pos + marker.size();
  const std::string head = key.substr(0, start), tail = key.substr(start);
  static const std::vector<std::pair<std::string, std::string>> table{
      {"query.", "to_q."}, {"key.", "to_k."}, {"value.", "to_v."}, {"proj_attn.", "to_out.0."}};
  for (const auto& [old_name, new_name] : table)
    if (tail.rfind(old_name, 0) == 0) return head + new_name + tail.substr(old_name.size());
  return key;
}

AutoencoderKL load_autoencoder_kl(const std::string& dir, const ModelOptions& options, const std::string& variant) {
  const VAEConfig config = VAEConfig::from_file(dir + "/config.json");
  AutoencoderKL vae(config, options.tensor_options());
  const WeightIndex weights = WeightIndex::open(find_weights_file(dir, "diffusion_pytorch_model", variant));
  WeightLoadOptions load;
  load.rename = vae_legacy_key_alias;
  load_weights(*vae, weights, load);
  vae->eval();
  return vae;
}

}  // namespace aniclipart::models
