// UNet3DConditionModel configuration, read from a diffusers `unet/config.json`.
#pragma once

#include <string>
#include <vector>

namespace aniclipart::models {

/// Every architecture field the UNet3D needs; defaults are diffusers' class defaults (= the real
/// text-to-video-ms-1.7b model), so a config that omits keys means what it means to diffusers.
struct UNet3DConfig {
  int64_t in_channels = 4;
  int64_t out_channels = 4;
  int64_t sample_size = 32;  ///< latent size the model was trained at (informational)
  std::vector<std::string> down_block_types{"CrossAttnDownBlock3D", "CrossAttnDownBlock3D", "CrossAttnDownBlock3D",
                                            "DownBlock3D"};
  std::vector<std::string> up_block_types{"UpBlock3D", "CrossAttnUpBlock3D", "CrossAttnUpBlock3D",
                                          "CrossAttnUpBlock3D"};
  std::vector<int64_t> block_out_channels{320, 640, 1280, 1280};
  int64_t layers_per_block = 2;
  int64_t downsample_padding = 1;
  double mid_block_scale_factor = 1.0;
  std::string act_fn = "silu";
  int64_t norm_num_groups = 32;
  double norm_eps = 1e-5;
  int64_t cross_attention_dim = 1024;
  /// Channels per attention head, per down block (diffusers calls it attention_head_dim; the head count
  /// of a transformer on C channels is C / this). One entry per down block.
  std::vector<int64_t> attention_head_dim{64, 64, 64, 64};
  bool flip_sin_to_cos = true;  ///< timestep embedding order [cos, sin] (fixed in UNet3DConditionModel)
  double freq_shift = 0.0;      ///< timestep embedding frequency shift (fixed 0 in UNet3DConditionModel)

  /// Parses a diffusers UNet3DConditionModel config (JSON text). Missing keys keep the defaults;
  /// an int attention_head_dim is broadcast to every block. Throws aniclipart::Error(BadInput) naming
  /// `source` on malformed or unsupported values (unknown block types, num_attention_heads set,
  /// time_cond_proj_dim set, act_fn other than silu).
  static UNet3DConfig from_json(const std::string& json_text, const std::string& source = "unet config");
  /// Reads and parses `path` (a config.json file).
  static UNet3DConfig from_file(const std::string& path);
  /// The time-embedding width, 4 · block_out_channels[0].
  int64_t time_embed_dim() const { return 4 * block_out_channels.at(0); }
};

}  // namespace aniclipart::models
