#include "aniclipart/models/vae/vae_config.h"

#include <nlohmann/json.hpp>


#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "models/config_json.h"

namespace aniclipart::models {

using detail::read_if_present;

VAEConfig VAEConfig::from_json(const std::string& json_text, const std::string& source) {
  VAEConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(json_text);
    if (j.contains("_class_name") && j.at("_class_name") != "AutoencoderKL")
      throw input_error(source, "_class_name is " + j.at("_class_name").dump() + ", expected AutoencoderKL");
    read_if_present(j, "in_channels", c.in_channels);
    read_if_present(j, "out_channels", c.out_channels);
    read_if_present(j, "latent_channels", c.latent_channels);
    read_if_present(j, "block_out_channels", c.block_out_channels);
    read_if_present(j, "layers_per_block", c.layers_per_block);
    read_if_present(j, "norm_num_groups", c.norm_num_groups);
    read_if_present(j, "act_fn", c.act_fn);
    read_if_present(j, "sample_size", c.sample_size);
    read_if_present(j, "scaling_factor", c.scaling_factor);
    read_if_present(j, "mid_block_add_attention", c.mid_block_add_attention);
    read_if_present(j, "use_quant_conv", c.use_quant_conv);
    read_if_present(j, "use_post_quant_conv", c.use_post_quant_conv);
    const size_t nb = c.block_out_channels.size();
    std::vector<std::string> down(nb, "DownEncoderBlock2D"), up(nb, "UpDecoderBlock2D");
    read_if_present(j, "down_block_types", down);
    read_if_present(j, "up_block_types", up);
    if (down.size() != nb || up.size() != nb)
      throw input_error(source, "down/up_block_types must have one entry per block_out_channels entry");
    for (const auto& t : down)
      if (t != "DownEncoderBlock2D") throw input_error(source, "unsupported down block type " + t);
    for (const auto& t : up)
      if (t != "UpDecoderBlock2D") throw input_error(source, "unsupported up block type " + t);
    if (j.contains("shift_factor") && !j.at("shift_factor").is_null())
      throw input_error(source, "shift_factor is not supported");
  } catch (const nlohmann::json::exception& e) {
    throw input_error(source, std::string("malformed AutoencoderKL config: ") + e.what());
  }
  if (c.block_out_channels.empty()) throw input_error(source, "block_out_channels is empty");
  if (c.act_fn != "silu") throw input_error(source, "unsupported act_fn " + c.act_fn + " (only silu)");
  for (int64_t ch : c.block_out_channels)
    if (ch % c.norm_num_groups != 0) throw input_error(source, "block_out_channels must be divisible by norm_num_groups");
  if (c.layers_per_block < 1) throw input_error(source, "layers_per_block must be >= 1");
  return c;
}

VAEConfig VAEConfig::from_file(const std::string& path) {
  return from_json(core::read_file(path), path);
}

}  // namespace aniclipart::models
