// UNet2DConditionModel configuration (Stable Diffusion 1.x), read from a diffusers `unet/config.json`.
#pragma once

#include <string>
#include <vector>

namespace aniclipart::models {

/// Every architecture field the image UNet needs; defaults are diffusers' class defaults, which are
/// Stable Diffusion 1.5's values except cross_attention_dim (1280 in the class, 768 in SD 1.5's file).
struct UNet2DConfig {
  int64_t in_channels = 4;
  int64_t out_channels = 4;
  int64_t sample_size = 64;  ///< latent size the model was trained at (64 = 512 px for SD 1.5)
  std::vector<std::string> down_block_types{"CrossAttnDownBlock2D", "CrossAttnDownBlock2D", "CrossAttnDownBlock2D",
                                            "DownBlock2D"};
  std::vector<std::string> up_block_types{"UpBlock2D", "CrossAttnUpBlock2D", "CrossAttnUpBlock2D",
                                          "CrossAttnUpBlock2D"};
  std::vector<int64_t> block_out_channels{320, 640, 1280, 1280};
  int64_t layers_per_block = 2;
  int64_t downsample_padding = 1;
  double mid_block_scale_factor = 1.0;
  std::string act_fn = "silu";
  int64_t norm_num_groups = 32;
  double norm_eps = 1e-5;
  int64_t cross_attention_dim = 1280;
  /// Attention heads per down block. diffusers reads `num_attention_heads`, and when it is null falls
  /// back to `attention_head_dim` — which therefore means the head COUNT here (8 for SD 1.5: 320
  /// channels = 8 heads of 40), unlike the UNet3D where it is the channels per head.
  std::vector<int64_t> num_heads{8, 8, 8, 8};
  bool use_linear_projection = false;  ///< proj_in/proj_out Linear (SD 2.x) instead of 1×1 Conv (SD 1.x)
  bool center_input_sample = false;    ///< sample ← 2·sample − 1 first
  bool flip_sin_to_cos = true;         ///< timestep embedding order [cos, sin]
  double freq_shift = 0.0;             ///< timestep embedding frequency shift
  int64_t time_embedding_dim = 0;      ///< 0: 4 · block_out_channels[0]

  /// Parses a diffusers UNet2DConditionModel config (JSON text). Missing or null keys keep the
  /// defaults; an int attention_head_dim / num_attention_heads is broadcast to every block. Throws
  /// aniclipart::Error(BadInput) naming `source` on malformed values and on every feature this port
  /// does not implement (class or addition embeddings, several transformer layers per block,
  /// dual or only-cross attention, scale-shift time conditioning, other block or mid-block types,
  /// conv kernels other than 3, Fourier time embedding, …), instead of silently computing something else.
  static UNet2DConfig from_json(const std::string& json_text, const std::string& source = "unet config");
  /// Reads and parses `path` (a config.json file).
  static UNet2DConfig from_file(const std::string& path);
  /// The time-embedding width: time_embedding_dim, or 4 · block_out_channels[0].
  int64_t time_embed_dim() const { return time_embedding_dim > 0 ? time_embedding_dim : 4 * block_out_channels.at(0); }
};

/// The `_class_name` of a diffusers config.json file ("" when it has none). Throws Error(BadInput)
/// naming `path` when the file is missing or not JSON.
std::string config_class_name(const std::string& path);

}  // namespace aniclipart::models
