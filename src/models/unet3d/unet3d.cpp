#include "aniclipart/models/unet3d/unet3d.h"

#include <ATen/ATen.h>

#include <torch/nn/modules/container/modulelist.h>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/weights.h"

namespace aniclipart::models {

UNet3DConditionModelImpl::UNet3DConditionModelImpl(const UNet3DConfig& cfg, const at::TensorOptions& options)
    : config(cfg) {
  const auto& ch = config.block_out_channels;
  const int64_t temb = config.time_embed_dim();
  Block3DOptions o;
  o.temb_channels = temb;
  o.groups = config.norm_num_groups;
  o.eps = config.norm_eps;
  o.cross_attention_dim = config.cross_attention_dim;
  o.tensor_options = options;

  register_unet_stem(*this, config.in_channels, ch[0], temb, options, conv_in, time_linear_1, time_linear_2);
  // transformer_in: always 8 heads of attention_head_dim channels (t2v-networks.md §0.1).
  transformer_in = register_module(
      "transformer_in", TransformerTemporalModel(ch[0], 8, config.attention_head_dim[0], config.norm_num_groups, options));

  std::vector<bool> down_attention, up_attention;
  for (const auto& t : config.down_block_types) down_attention.push_back(t == "CrossAttnDownBlock3D");
  for (const auto& t : config.up_block_types) up_attention.push_back(t == "CrossAttnUpBlock3D");
  build_unet_blocks(*this, ch, config.layers_per_block, down_attention, up_attention, config.downsample_padding,
                    config.mid_block_scale_factor, o,
                    [&](Block3DOptions& b, int64_t level) { b.head_dim = config.attention_head_dim[level]; },
                    down_blocks, mid_block, up_blocks);
  conv_norm_out = register_module("conv_norm_out", GroupNorm(config.norm_num_groups, ch[0], config.norm_eps, options));
  conv_out = register_module("conv_out", conv2d(ch[0], config.out_channels, 3, 1, 1, options));
}

at::Tensor UNet3DConditionModelImpl::forward(const at::Tensor& sample, const at::Tensor& timestep,
                                             const at::Tensor& encoder_hidden_states) {
  ANICLIPART_CHECK(sample.dim() == 5 && sample.size(1) == config.in_channels, "sample must have shape [B, ",
                   config.in_channels, ", F, h, w], got ", sample.sizes());
  const int64_t b = sample.size(0), f = sample.size(2), h = sample.size(3), w = sample.size(4);
  ANICLIPART_CHECK(encoder_hidden_states.dim() == 3 && encoder_hidden_states.size(0) == b &&
                       encoder_hidden_states.size(2) == config.cross_attention_dim,
                   "encoder_hidden_states must have shape [", b, ", S, ", config.cross_attention_dim, "], got ",
                   encoder_hidden_states.sizes());
  ANICLIPART_CHECK(timestep.dim() == 0 || (timestep.dim() == 1 && (timestep.size(0) == b || timestep.size(0) == 1)),
                   "timestep must be 0-d, [1] or [", b, "], got ", timestep.sizes());
  const auto dtype = conv_in->weight.scalar_type();

  at::Tensor emb = unet_time_embedding(timestep, b, sample.device(), config.block_out_channels[0],
                                       config.flip_sin_to_cos, config.freq_shift, time_linear_1, time_linear_2,
                                       dtype);                                                  // [B, temb]
  emb = emb.repeat_interleave(f, 0);                                                            // [B·F, temb]
  at::Tensor ctx = encoder_hidden_states.repeat_interleave(f, 0);                               // [B·F, S, D]

  at::Tensor x = sample.permute({0, 2, 1, 3, 4}).reshape({b * f, config.in_channels, h, w});    // [B·F, 4, h, w]
  x = conv_in->forward(x);                                                                      // [B·F, C0, h, w]
  x = transformer_in->forward(x, f);                                                            // [B·F, C0, h, w]
  x = unet_body(down_blocks, mid_block, up_blocks, x, emb, ctx, f);                             // [B·F, C0, h, w]
  x = conv_out->forward(at::silu(conv_norm_out->forward(x)));                                   // [B·F, out, h, w]
  return x.view({b, f, config.out_channels, h, w}).permute({0, 2, 1, 3, 4}).contiguous();       // [B, out, F, h, w]
}

UNet3DConditionModel load_unet3d(const std::string& dir, const ModelOptions& options, const std::string& variant) {
  const UNet3DConfig config = UNet3DConfig::from_file(dir + "/config.json");
  UNet3DConditionModel model(config, options.tensor_options());
  const WeightIndex weights = WeightIndex::open(find_weights_file(dir, "diffusion_pytorch_model", variant));
  load_weights(*model, weights);
  model->eval();
  return model;
}

}  // namespace aniclipart::models
