#include "aniclipart/models/unet2d/unet2d_config.h"

#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "models/config_json.h"

namespace aniclipart::models {

using detail::read_if_present;

namespace {

// Keys whose non-default values select features this port does not implement: key, what it must be.
void reject_unsupported(const nlohmann::json& j, const std::string& source) {
  auto null_or = [&](const char* key, const nlohmann::json& allowed) {
    if (!j.contains(key) || j.at(key).is_null() || j.at(key) == allowed) return;
    throw input_error(source, str_cat(key, " is ", j.at(key).dump(), "; only ", allowed.dump(),
                                      " (or null) is supported by UNet2DConditionModel here"));
  };
  auto must_be_null = [&](const char* key) {
    if (j.contains(key) && !j.at(key).is_null())
      throw input_error(source, str_cat(key, " is ", j.at(key).dump(), "; only null is supported"));
  };
  for (const char* key : {"class_embed_type", "addition_embed_type", "time_cond_proj_dim", "encoder_hid_dim",
                          "encoder_hid_dim_type", "num_class_embeds", "projection_class_embeddings_input_dim",
                          "timestep_post_act", "time_embedding_act_fn", "cross_attention_norm",
                          "reverse_transformer_layers_per_block", "mid_block_only_cross_attention"})
    must_be_null(key);
  null_or("transformer_layers_per_block", 1);
  null_or("only_cross_attention", false);
  null_or("dual_cross_attention", false);
  null_or("class_embeddings_concat", false);
  null_or("resnet_time_scale_shift", "default");
  null_or("resnet_skip_time_act", false);
  null_or("resnet_out_scale_factor", 1.0);
  null_or("conv_in_kernel", 3);
  null_or("conv_out_kernel", 3);
  null_or("time_embedding_type", "positional");
  null_or("mid_block_type", "UNetMidBlock2DCrossAttn");
  null_or("attention_type", "default");
}

std::vector<int64_t> per_block(const nlohmann::json& v, size_t blocks) {
  if (v.is_number_integer()) return std::vector<int64_t>(blocks, v.get<int64_t>());
  return v.get<std::vector<int64_t>>();
}

}  // namespace

UNet2DConfig UNet2DConfig::from_json(const std::string& json_text, const std::string& source) {
  UNet2DConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(json_text);
    if (j.contains("_class_name") && j.at("_class_name") != "UNet2DConditionModel")
      throw input_error(source, "_class_name is " + j.at("_class_name").dump() + ", expected UNet2DConditionModel");
    reject_unsupported(j, source);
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
    read_if_present(j, "use_linear_projection", c.use_linear_projection);
    read_if_present(j, "center_input_sample", c.center_input_sample);
    read_if_present(j, "flip_sin_to_cos", c.flip_sin_to_cos);
    read_if_present(j, "freq_shift", c.freq_shift);
    read_if_present(j, "time_embedding_dim", c.time_embedding_dim);
    const size_t nb = c.down_block_types.size();
    c.num_heads.assign(nb, 8);
    // diffusers: num_attention_heads = num_attention_heads or attention_head_dim.
    if (j.contains("num_attention_heads") && !j.at("num_attention_heads").is_null())
      c.num_heads = per_block(j.at("num_attention_heads"), nb);
    else if (j.contains("attention_head_dim") && !j.at("attention_head_dim").is_null())
      c.num_heads = per_block(j.at("attention_head_dim"), nb);
  } catch (const nlohmann::json::exception& e) {
    throw input_error(source, std::string("malformed UNet2D config: ") + e.what());
  }
  const size_t nb = c.block_out_channels.size();
  if (nb == 0 || c.down_block_types.size() != nb || c.up_block_types.size() != nb)
    throw input_error(source, "block_out_channels, down_block_types and up_block_types must have the same length");
  if (c.num_heads.size() != nb) throw input_error(source, "attention_head_dim must have one entry per block");
  for (const auto& t : c.down_block_types)
    if (t != "CrossAttnDownBlock2D" && t != "DownBlock2D") throw input_error(source, "unsupported down block type " + t);
  for (const auto& t : c.up_block_types)
    if (t != "CrossAttnUpBlock2D" && t != "UpBlock2D") throw input_error(source, "unsupported up block type " + t);
  if (c.act_fn != "silu") throw input_error(source, "unsupported act_fn " + c.act_fn + " (only silu)");
  for (size_t i = 0; i < nb; ++i) {
    if (c.block_out_channels[i] % c.norm_num_groups != 0)
      throw input_error(source, "block_out_channels must be divisible by norm_num_groups");
    if (c.num_heads[i] <= 0 || c.block_out_channels[i] % c.num_heads[i] != 0)
      throw input_error(source, "block_out_channels must be divisible by the attention head count (attention_head_dim)");
  }
  if (c.layers_per_block < 1) throw input_error(source, "layers_per_block must be >= 1");
  return c;
}

UNet2DConfig UNet2DConfig::from_file(const std::string& path) { return from_json(core::read_file(path), path); }

std::string config_class_name(const std::string& path) {
  try {
    const nlohmann::json j = nlohmann::json::parse(core::read_file(path));
    return j.contains("_class_name") && j.at("_class_name").is_string() ? j.at("_class_name").get<std::string>() : "";
  } catch (const nlohmann::json::exception& e) {
    throw input_error(path, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace aniclipart::models
