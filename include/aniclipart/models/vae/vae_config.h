// AutoencoderKL configuration, read from a diffusers `vae/config.json`.
#pragma once

#include <string>
#include <vector>

namespace aniclipart::models {

/// Architecture fields of diffusers' AutoencoderKL; defaults are the class defaults (missing keys in an
/// old config mean what they mean to diffusers: mid-block attention on, quant convs on).
struct VAEConfig {
  int64_t in_channels = 3;
  int64_t out_channels = 3;
  int64_t latent_channels = 4;
  std::vector<int64_t> block_out_channels{64};
  int64_t layers_per_block = 1;
  int64_t norm_num_groups = 32;
  std::string act_fn = "silu";
  int64_t sample_size = 32;  ///< informational
  double scaling_factor = 0.18215;
  bool mid_block_add_attention = true;
  bool use_quant_conv = true;
  bool use_post_quant_conv = true;

  /// Parses a diffusers AutoencoderKL config (JSON text). Block types must be DownEncoderBlock2D /
  /// UpDecoderBlock2D, act_fn silu, shift_factor null; otherwise Error(BadInput) naming `source`.
  static VAEConfig from_json(const std::string& json_text, const std::string& source = "vae config");
  /// Reads and parses `path` (a config.json file).
  static VAEConfig from_file(const std::string& path);
  /// Spatial down-sampling factor of the latent, 2^(number of blocks − 1).
  int64_t downsample_factor() const { return int64_t{1} << (block_out_channels.size() - 1); }
};

}  // namespace aniclipart::models
