#include "aniclipart/models/unet2d/unet2d.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/weights.h"

namespace aniclipart::models {

UNet2DConditionModelImpl::UNet2DConditionModelImpl(const UNet2DConfig& cfg, const at::TensorOptions& options)
    : config(cfg) {
  const auto& ch = config.block_out_channels;
  const int64_t temb = config.time_embed_dim();
  Block3DOptions o;
  o.temb_channels = temb;
  o.groups = config.norm_num_groups;
  o.eps = config.norm_eps;
  o.cross_attention_dim = config.cross_attention_dim;
  o.temporal = false;
  o.linear_projection = config.use_linear_projection;
  o.tensor_options = options;

  register_unet_stem(*this, config.in_channels, ch[0], temb, options, conv_in, time_linear_1, time_linear_2);

  std::vector<bool> down_attention, up_attention;
  for (const auto& t : config.down_block_types) down_attention.push_back(t == "CrossAttnDownBlock2D");
  for (const auto& t : config.up_block_types) up_attention.push_back(t == "CrossAttnUpBlock2D");
  build_unet_blocks(*this, ch, config.layers_per_block, down_attention, up_attention, config.downsample_padding,
                    config.mid_block_scale_factor, o,
                    [&](Block3DOptions& b, int64_t level) { b.num_heads = config.num_heads[level]; },
                    down_blocks, mid_block, up_blocks);
  conv_norm_out = register_module("conv_norm_out", GroupNorm(config.norm_num_groups, ch[0], config.norm_eps, options));
  conv_out = register_module("conv_out", conv2d(ch[0], config.out_channels, 3, 1, 1, options));
}

at::Tensor UNet2DConditionModelImpl::forward(const at::Tensor& sample, const at::Tensor& timestep,
                                             const at::Tensor& encoder_hidden_states) {
  ANICLIPART_CHECK(sample.dim() == 4 && sample.size(1) == config.in_channels, "sample must have shape [B, ",
                   config.in_channels, ", h, w], got ", sample.sizes());
  const int64_t b = sample.size(0);
  ANICLIPART_CHECK(encoder_hidden_states.dim() == 3 && encoder_hidden_states.size(0) == b &&
                       encoder_hidden_states.size(2) == config.cross_attention_dim,
                   "encoder_hidden_states must have shape [", b, ", S, ", config.cross_attention_dim, "], got ",
                   encoder_hidden_states.sizes());
  ANICLIPART_CHECK(timestep.dim() == 0 || (timestep.dim() == 1 && (timestep.size(0) == b || timestep.size(0) == 1)),
                   "timestep must be 0-d, [1] or [", b, "], got ", timestep.sizes());
  const auto dtype = conv_in->weight.scalar_type();

  const at::Tensor emb = unet_time_embedding(timestep, b, sample.device(), config.block_out_channels[0],
                                             config.flip_sin_to_cos, config.freq_shift, time_linear_1, time_linear_2,
                                             dtype);                                            // [B, temb]

  at::Tensor x = config.center_input_sample ? sample * 2.0 - 1.0 : sample;                      // [B, 4, h, w]
  x = conv_in->forward(x);                                                                      // [B, C0, h, w]
  x = unet_body(down_blocks, mid_block, up_blocks, x, emb, encoder_hidden_states, 1);          // [B, C0, h, w]
  return conv_out->forward(at::silu(conv_norm_out->forward(x)));                                // [B, out, h, w]
}

UNet2DConditionModel load_unet2d(const std::string& dir, const ModelOptions& options, const std::string& variant) {
  const UNet2DConfig config = UNet2DConfig::from_file(dir + "/config.json");
  UNet2DConditionModel model(config, options.tensor_options());
  const WeightIndex weights = WeightIndex::open(find_weights_file(dir, "diffusion_pytorch_model", variant));
  load_weights(*model, weights);
  model->eval();
  return model;
}

}  // namespace aniclipart::models
