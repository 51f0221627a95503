#include "aniclipart/models/unet3d/blocks.h"

#include <ATen/ATen.h>

#include <torch/nn/modules/container/modulelist.h>

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::models {

namespace {

// Registers `items` as a ModuleList child called `name` (children "0", "1", …).
template <typename Holder>
void register_list(torch::nn::Module& parent, const std::string& name, const std::vector<Holder>& items) {
  torch::nn::ModuleList list;
  for (const auto& item : items) list->push_back(item.ptr());
  parent.register_module(name, list);
}

Transformer2DModel spatial(int64_t c, const Block3DOptions& o) {
  const int64_t heads = o.num_heads > 0 ? o.num_heads : c / o.head_dim;
  return Transformer2DModel(c, heads, c / heads, o.cross_attention_dim, o.groups, o.tensor_options,
                            o.linear_projection);
}

TransformerTemporalModel temporal(int64_t c, const Block3DOptions& o) {
  return TransformerTemporalModel(c, c / o.head_dim, o.head_dim, o.groups, o.tensor_options);
}

// Appends one layer to a block: resnets.j (in → out channels) and temp_convs.j, and with attention
// attentions.j and temp_attentions.j (without the temporal ones for the 2-D blocks).
template <typename Block>
void add_layer(Block& b, int64_t in_channels, int64_t out_channels, bool with_attention, double output_scale,
               const Block3DOptions& o) {
  b.resnets.emplace_back(in_channels, out_channels, o.temb_channels, o.groups, o.eps, output_scale, o.tensor_options);
  if (o.temporal) b.temp_convs.emplace_back(out_channels, o.groups, o.tensor_options);
  if (with_attention) {
    b.attentions.push_back(spatial(out_channels, o));
    if (o.temporal) b.temp_attentions.push_back(temporal(out_channels, o));
  }
}

// Registers a block's layer lists under the checkpoint's names, in the checkpoint's order (3-D:
// resnets, temp_convs, attentions, temp_attentions; 2-D: attentions, resnets).
template <typename Block>
void register_layers(Block& b) {
  if (b.temp_convs.empty()) {
    if (!b.attentions.empty()) register_list(b, "attentions", b.attentions);
    register_list(b, "resnets", b.resnets);
    return;
  }
  register_list(b, "resnets", b.resnets);
  register_list(b, "temp_convs", b.temp_convs);
  if (!b.attentions.empty()) {
    register_list(b, "attentions", b.attentions);
    register_list(b, "temp_attentions", b.temp_attentions);
  }
}

// Layer j of a block: resnet → temporal conv [→ spatial → temporal transformer]; x [N, C, H, W] → [N, out, H, W].
template <typename Block>
at::Tensor layer_forward(Block& b, size_t j, at::Tensor x, const at::Tensor& temb, const at::Tensor& context,
                         int64_t num_frames) {
  x = b.resnets[j]->forward(x, temb);
  if (j < b.temp_convs.size()) x = b.temp_convs[j]->forward(x, num_frames);
  if (j < b.attentions.size()) {
    x = b.attentions[j]->forward(x, context);
    if (j < b.temp_attentions.size()) x = b.temp_attentions[j]->forward(x, num_frames);
  }
  return x;
}

}  // namespace

DownBlock3DImpl::DownBlock3DImpl(int64_t in_channels, int64_t out_channels, int64_t num_layers, bool with_attention,
                                 bool add_downsample, int64_t downsample_padding, const Block3DOptions& o) {
  for (int64_t j = 0; j < num_layers; ++j)
    add_layer(*this, j == 0 ? in_channels : out_channels, out_channels, with_attention, 1.0, o);
  register_layers(*this);
  if (add_downsample) {
    downsampler = Downsample2D(out_channels, downsample_padding, o.tensor_options);
    register_list(*this, "downsamplers", std::vector<Downsample2D>{downsampler});
  }
}

at::Tensor DownBlock3DImpl::forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context,
                                    int64_t num_frames, std::vector<at::Tensor>& skips) {
  for (size_t j = 0; j < resnets.size(); ++j) {
    x = layer_forward(*this, j, x, temb, context, num_frames);      // [N, out, H, W]
    skips.push_back(x);
  }
  if (downsampler) {
    x = downsampler->forward(x);                                    // [N, out, H/2, W/2]
    skips.push_back(x);
  }
  return x;
}

MidBlock3DImpl::MidBlock3DImpl(int64_t channels, double output_scale, const Block3DOptions& o) {
  add_layer(*this, channels, channels, true, output_scale, o);   // the attention follows the first resnet only
  add_layer(*this, channels, channels, false, output_scale, o);
  register_layers(*this);
}

at::Tensor MidBlock3DImpl::forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context,
                                   int64_t num_frames) {
  x = layer_forward(*this, 0, x, temb, context, num_frames);        // [N, C, H, W], with attention
  return layer_forward(*this, 1, x, temb, context, num_frames);     // [N, C, H, W], without
}

UpBlock3DImpl::UpBlock3DImpl(int64_t in_channels, int64_t prev_out_channels, int64_t out_channels,
                             int64_t num_layers, bool with_attention, bool add_upsample, const Block3DOptions& o) {
  for (int64_t j = 0; j < num_layers; ++j) {
    const int64_t skip_channels = j == num_layers - 1 ? in_channels : out_channels;
    const int64_t x_channels = j == 0 ? prev_out_channels : out_channels;
    add_layer(*this, x_channels + skip_channels, out_channels, with_attention, 1.0, o);
  }
  register_layers(*this);
  if (add_upsample) {
    upsampler = Upsample2D(out_channels, o.tensor_options);
    register_list(*this, "upsamplers", std::vector<Upsample2D>{upsampler});
  }
}

at::Tensor UpBlock3DImpl::forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context,
                                  int64_t num_frames, std::vector<at::Tensor>& skips,
                                  c10::optional<std::vector<int64_t>> upsample_size) {
  for (size_t j = 0; j < resnets.size(); ++j) {
    ANICLIPART_CHECK(!skips.empty(), "up block ran out of skip connections");
    at::Tensor skip = skips.back();                                 // [N, Cs, H, W]
    skips.pop_back();
    x = at::cat({x, skip}, 1);                                      // [N, Cx + Cs, H, W]
    x = layer_forward(*this, j, x, temb, context, num_frames);      // [N, out, H, W]
  }
  if (upsampler) x = upsampler->forward(x, upsample_size);          // [N, out, 2H, 2W]
  return x;
}

at::Tensor timestep_embedding(const at::Tensor& timesteps, int64_t dim, bool flip_sin_to_cos, double freq_shift) {
  ANICLIPART_CHECK(timesteps.dim() == 1, "timesteps must have shape [B], got ", timesteps.sizes());
  const int64_t half = dim / 2;
  const auto f32 = at::TensorOptions().dtype(at::kFloat).device(timesteps.device());
  at::Tensor exponent = at::arange(0, half, f32) * (-std::log(10000.0));              // [half]
  exponent = exponent / (static_cast<double>(half) - freq_shift);                     // [half]
  at::Tensor freqs = at::exp(exponent);                                               // [half]
  at::Tensor args = timesteps.to(at::kFloat).unsqueeze(1) * freqs.unsqueeze(0);       // [B, half]
  at::Tensor emb = flip_sin_to_cos ? at::cat({at::cos(args), at::sin(args)}, -1)
                                   : at::cat({at::sin(args), at::cos(args)}, -1);     // [B, 2·half]
  if (dim % 2 == 1) emb = at::constant_pad_nd(emb, {0, 1}, 0);                        // [B, dim]
  return emb;
}

void register_unet_stem(torch::nn::Module& unet, int64_t in_channels, int64_t c0, int64_t temb,
                        const at::TensorOptions& options, Conv& conv_in, Linear& time_linear_1, Linear& time_linear_2) {
  conv_in = unet.register_module("conv_in", conv2d(in_channels, c0, 3, 1, 1, options));
  time_linear_1 = Linear(c0, temb, true, options);
  time_linear_2 = Linear(temb, temb, true, options);
  unet.register_module("time_embedding",
                       indexed_children({{"linear_1", time_linear_1.ptr()}, {"linear_2", time_linear_2.ptr()}}));
}

at::Tensor unet_time_embedding(const at::Tensor& timestep, int64_t batch, const at::Device& device, int64_t dim,
                               bool flip_sin_to_cos, double freq_shift, Linear& time_linear_1, Linear& time_linear_2,
                               at::ScalarType dtype) {
  const at::Tensor t = timestep.to(device).reshape({-1}).expand({batch});                            // [B]
  const at::Tensor t_emb = timestep_embedding(t, dim, flip_sin_to_cos, freq_shift).to(dtype);       // [B, dim]
  return time_linear_2->forward(at::silu(time_linear_1->forward(t_emb)));                            // [B, temb]
}

void build_unet_blocks(torch::nn::Module& unet, const std::vector<int64_t>& ch, int64_t layers,
                       const std::vector<bool>& down_attention, const std::vector<bool>& up_attention,
                       int64_t downsample_padding, double mid_scale, Block3DOptions o,
                       const std::function<void(Block3DOptions&, int64_t)>& heads, std::vector<DownBlock3D>& down,
                       MidBlock3D& mid, std::vector<UpBlock3D>& up) {
  const int64_t nb = static_cast<int64_t>(ch.size());
  torch::nn::ModuleList down_list, up_list;
  int64_t out = ch[0];
  for (int64_t i = 0; i < nb; ++i) {
    const int64_t in = out;
    out = ch[i];
    heads(o, i);
    down.emplace_back(in, out, layers, down_attention[i], i != nb - 1, downsample_padding, o);
    down_list->push_back(down.back().ptr());
  }
  unet.register_module("down_blocks", down_list);
  // Up blocks mirror the down blocks: channels and head settings reversed.
  out = ch[nb - 1];
  for (int64_t i = 0; i < nb; ++i) {
    const int64_t prev = out;
    out = ch[nb - 1 - i];
    const int64_t in = ch[std::max<int64_t>(nb - 2 - i, 0)];
    heads(o, nb - 1 - i);
    up.emplace_back(in, prev, out, layers + 1, up_attention[i], i != nb - 1, o);
    up_list->push_back(up.back().ptr());
  }
  unet.register_module("up_blocks", up_list);
  heads(o, nb - 1);
  mid = unet.register_module("mid_block", MidBlock3D(ch[nb - 1], mid_scale, o));
}

at::Tensor unet_body(std::vector<DownBlock3D>& down, MidBlock3D& mid, std::vector<UpBlock3D>& up, at::Tensor x,
                     const at::Tensor& temb, const at::Tensor& context, int64_t num_frames) {
  const int64_t nb = static_cast<int64_t>(down.size());
  // Upsampling needs explicit sizes when h or w is not a multiple of 2^(number of upsamplers).
  const int64_t factor = int64_t{1} << (nb - 1);
  const bool explicit_sizes = x.size(2) % factor != 0 || x.size(3) % factor != 0;
  std::vector<at::Tensor> skips{x};
  for (auto& block : down) x = block->forward(x, temb, context, num_frames, skips);  // [N, Ci, h_i, w_i]
  x = mid->forward(x, temb, context, num_frames);                                   // [N, Cn, h_n, w_n]
  for (int64_t i = 0; i < nb; ++i) {
    c10::optional<std::vector<int64_t>> size;
    const size_t n_res = up[i]->resnets.size();
    if (explicit_sizes && i != nb - 1 && skips.size() > n_res) {
      const at::Tensor& next = skips[skips.size() - n_res - 1];
      size = std::vector<int64_t>{next.size(2), next.size(3)};
    }
    x = up[i]->forward(x, temb, context, num_frames, skips, size);                   // [N, C, h', w']
  }
  return x;
}

}  // namespace aniclipart::models
