#include "aniclipart/models/unet3d/blocks.h"

#include <ATen/ATen.h>

#include <torch/nn/modules/container/modulelist.h>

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
  return Transformer2DModel(c, c / o.head_dim, o.head_dim, o.cross_attention_dim, o.groups, o.tensor_options);
}

TransformerTemporalModel temporal(int64_t c, const Block3DOptions& o) {
  return TransformerTemporalModel(c, c / o.head_dim, o.head_dim, o.groups, o.tensor_options);
}

}  // namespace

DownBlock3DImpl::DownBlock3DImpl(int64_t in_channels, int64_t out_channels, int64_t num_layers, bool with_attention,
                                 bool add_downsample, int64_t downsample_padding, const Block3DOptions& o) {
  for (int64_t j = 0; j < num_layers; ++j) {
    resnets.emplace_back(j == 0 ? in_channels : out_channels, out_channels, o.temb_channels, o.groups, o.eps, 1.0,
                         o.tensor_options);
    temp_convs.emplace_back(out_channels, o.groups, o.tensor_options);
    if (with_attention) {
      attentions.push_back(spatial(out_channels, o));
      temp_attentions.push_back(temporal(out_channels, o));
    }
  }
  register_list(*this, "resnets", resnets);
  register_list(*this, "temp_convs", temp_convs);
  if (with_attention) {
    register_list(*this, "attentions", attentions);
    register_list(*this, "temp_attentions", temp_attentions);
  }
  if (add_downsample) {
    downsampler = Downsample2D(out_channels, downsample_padding, o.tensor_options);
    register_list(*this, "downsamplers", std::vector<Downsample2D>{downsampler});
  }
}

at::Tensor DownBlock3DImpl::forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context,
                                    int64_t num_frames, std::vector<at::Tensor>& skips) {
  for (size_t j = 0; j < resnets.size(); ++j) {
    x = resnets[j]->forward(x, temb);                               // [N, out, H, W]
    x = temp_convs[j]->forward(x, num_frames);                      // [N, out, H, W]
    if (!attentions.empty()) {
      x = attentions[j]->forward(x, context);                       // [N, out, H, W]
      x = temp_attentions[j]->forward(x, num_frames);               // [N, out, H, W]
    }
    skips.push_back(x);
  }
  if (downsampler) {
    x = downsampler->forward(x);                                    // [N, out, H/2, W/2]
    skips.push_back(x);
  }
  return x;
}

MidBlock3DImpl::MidBlock3DImpl(int64_t channels, double output_scale, const Block3DOptions& o) {
  for (int j = 0; j < 2; ++j) {
    resnets.emplace_back(channels, channels, o.temb_channels, o.groups, o.eps, output_scale, o.tensor_options);
    temp_convs.emplace_back(channels, o.groups, o.tensor_options);
  }
  attentions.push_back(spatial(channels, o));
  temp_attentions.push_back(temporal(channels, o));
  register_list(*this, "resnets", resnets);
  register_list(*this, "temp_convs", temp_convs);
  register_list(*this, "attentions", attentions);
  register_list(*this, "temp_attentions", temp_attentions);
}

at::Tensor MidBlock3DImpl::forward(at::Tensor x, const at::Tensor& temb, const at::Tensor& context,
                                   int64_t num_frames) {
  x = resnets[0]->forward(x, temb);                                 // [N, C, H, W]
  x = temp_convs[0]->forward(x, num_frames);                        // [N, C, H, W]
  x = attentions[0]->forward(x, context);                           // [N, C, H, W]
  x = temp_attentions[0]->forward(x, num_frames);                   // [N, C, H, W]
  x = resnets[1]->forward(x, temb);                                 // [N, C, H, W]
  return temp_convs[1]->forward(x, num_frames);                     // [N, C, H, W]
}

UpBlock3DImpl::UpBlock3DImpl(int64_t in_channels, int64_t prev_out_channels, int64_t out_channels,
                             int64_t num_layers, bool with_attention, bool add_upsample, const Block3DOptions& o) {
  for (int64_t j = 0; j < num_layers; ++j) {
    const int64_t skip_channels = j == num_layers - 1 ? in_channels : out_channels;
    const int64_t x_channels = j == 0 ? prev_out_channels : out_channels;
    resnets.emplace_back(x_channels + skip_channels, out_channels, o.temb_channels, o.groups, o.eps, 1.0,
                         o.tensor_options);
    temp_convs.emplace_back(out_channels, o.groups, o.tensor_options);
    if (with_attention) {
      attentions.push_back(spatial(out_channels, o));
      temp_attentions.push_back(temporal(out_channels, o));
    }
  }
  register_list(*this, "resnets", resnets);
  register_list(*this, "temp_convs", temp_convs);
  if (with_attention) {
    register_list(*this, "attentions", attentions);
    register_list(*this, "temp_attentions", temp_attentions);
  }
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
    x = resnets[j]->forward(x, temb);                               // [N, out, H, W]
    x = temp_convs[j]->forward(x, num_frames);                      // [N, out, H, W]
    if (!attentions.empty()) {
      x = attentions[j]->forward(x, context);                       // [N, out, H, W]
      x = temp_attentions[j]->forward(x, num_frames);               // [N, out, H, W]
    }
  }
  if (upsampler) x = upsampler->forward(x, upsample_size);          // [N, out, 2H, 2W]
  return x;
}

}  // namespace aniclipart::models
