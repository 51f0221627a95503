#include "aniclipart/models/unet3d/unet3d_config.h"

#include <nlohmann/json.hpp>


#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "models/config_json.h"

namespace aniclipart::models {

using detail::read_if_present;

UNet3DConfig UNet3DConfig::from_json(const std::string& json_text, const std::string& source) {
  UNet3DConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(json_text);
    if (j.contains("_class_name") && j.at("_class_name") != "UNet3DConditionModel")
      throw input_error(source, "_class_name is " + j.at("_class_name").dump() + ", expected UNet3DConditionModel");
    read_if_present(j, "in_channels", c.in_channels);
    read_if_present(j, "out_channels", c.out_channels);
    read_if_present(j, "sample_size", c.sample_size);
    read_if_present(j, "down_block_types", c.down_block_types);
    read_if_present(j, "up_block_types", c.up_block_types);
    read_if_present(j, "block_out_channels", c.block_out_channels);
    read_if_present(j, "layers_per_block", c.layers_per_block);
    read_if_present(j, "downsample_padding", c.downsample_padding);
    read_if_present(j, "mid_block_scale_factor", c.mid_block_scale_factor);
    read_if_present(j, "act_fn", c.act_fn);
    read_if_present(j, "norm_num_groups", c.norm_num_groups);
    read_if_present(j, "norm_eps", c.norm_eps);
    read_if_present(j, "cross_attention_dim", c.cross_attention_dim);
    c.attention_head_dim.assign(c.down_block_types.size(), 64);
    if (j.contains("attention_head_dim") && !j.at("attention_head_dim").is_null()) {
      const auto& a = j.at("attention_head_dim");
      if (a.is_number_integer()) c.attention_head_dim.assign(c.down_block_types.size(), a.get<int64_t>());
      else c.attention_head_dim = a.get<std::vector<int64_t>>();
    }
    if (j.contains("num_attention_heads") && !j.at("num_attention_heads").is_null())
      throw input_error(source, "num_attention_heads is set; UNet3DConditionModel does not support it");
    if (j.contains("time_cond_proj_dim") && !j.at("time_cond_proj_dim").is_null())
      throw input_error(source, "time_cond_proj_dim is not supported");
  } catch (const nlohmann::json::exception& e) {
    throw input_error(source, std::string("malformed UNet3D config: ") + e.what());
  }
  const size_t nb = c.block_out_channels.size();
  if (nb == 0 || c.down_block_types.size() != nb || c.up_block_types.size() != nb)
    throw input_error(source, "block_out_channels, down_block_types and up_block_types must have the same length");
  if (c.attention_head_dim.size() != nb) throw input_error(source, "attention_head_dim must have one entry per block");
  for (const auto& t : c.down_block_types)
    if (t != "CrossAttnDownBlock3D" && t != "DownBlock3D") throw input_error(source, "unsupported down block type " + t);
  for (const auto& t : c.up_block_types)
    if (t != "CrossAttnUpBlock3D" && t != "UpBlock3D") throw input_error(source, "unsupported up block type " + t);
  if (c.act_fn != "silu") throw input_error(source, "unsupported act_fn " + c.act_fn + " (only silu)");
  for (size_t i = 0; i < nb; ++i) {
    if (c.block_out_channels[i] % c.norm_num_groups != 0)
      throw input_error(source, "block_out_channels must be divisible by norm_num_groups");
    if (c.attention_head_dim[i] <= 0 || c.block_out_channels[i] % c.attention_head_dim[i] != 0)
      throw input_error(source, "block_out_channels must be divisible by attention_head_dim");
  }
  if (c.layers_per_block < 1) throw input_error(source, "layers_per_block must be >= 1");
  return c;
}

UNet3DConfig UNet3DConfig::from_file(const std::string& path) {
  return from_json(core::read_file(path), path);
}

}  // namespace aniclipart::models
