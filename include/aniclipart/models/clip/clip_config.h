// Configurations of the CLIP family, read from transformers' config.json (never hard-coded: every field
// falls back to the transformers default when absent or null, like PretrainedConfig does).
#pragma once

#include <cstdint>
#include <string>

namespace aniclipart::models {

/// CLIPTextConfig / XCLIPTextConfig.
struct CLIPTextConfig {
  int64_t vocab_size = 49408;
  int64_t hidden_size = 512;
  int64_t intermediate_size = 2048;
  int64_t num_hidden_layers = 12;
  int64_t num_attention_heads = 8;
  int64_t max_position_embeddings = 77;
  std::string hidden_act = "quick_gelu";
  double layer_norm_eps = 1e-5;
  int64_t eos_token_id = 49407;  ///< 2 (legacy configs) means: pool at argmax(input_ids)
};

/// CLIPVisionConfig / XCLIPVisionConfig (the mit_* and num_frames fields are used by X-CLIP only).
struct CLIPVisionConfig {
  int64_t hidden_size = 768;
  int64_t intermediate_size = 3072;
  int64_t num_hidden_layers = 12;
  int64_t num_attention_heads = 12;
  int64_t num_channels = 3;
  int64_t image_size = 224;
  int64_t patch_size = 32;
  std::string hidden_act = "quick_gelu";
  double layer_norm_eps = 1e-5;
  int64_t num_frames = 8;
  int64_t mit_hidden_size = 512;
  int64_t mit_intermediate_size = 2048;
  int64_t mit_num_hidden_layers = 1;
  int64_t mit_num_attention_heads = 8;
};

/// CLIPConfig: both towers plus the shared projection.
struct CLIPConfig {
  CLIPTextConfig text;
  CLIPVisionConfig vision;
  int64_t projection_dim = 512;
  double logit_scale_init_value = 2.6592;
};

/// XCLIPConfig: CLIP plus the prompt generator.
struct XCLIPConfig {
  CLIPTextConfig text;
  CLIPVisionConfig vision;
  int64_t projection_dim = 512;
  int64_t prompt_layers = 2;
  double prompt_alpha = 0.1;
  std::string prompt_hidden_act = "quick_gelu";
  int64_t prompt_num_attention_heads = 8;
  double logit_scale_init_value = 2.6592;
};

/// Reads a text config from `path`: a CLIPTextModel config.json, or the "text_config" of a CLIP/X-CLIP
/// config.json. Throws Error(BadInput) naming the file for unreadable JSON or an impossible value
/// (hidden_size not divisible by num_attention_heads, non-positive sizes, unknown hidden_act).
CLIPTextConfig load_clip_text_config(const std::string& path);
/// Reads a CLIPModel config.json (text_config, vision_config, projection_dim, logit_scale_init_value).
CLIPConfig load_clip_config(const std::string& path);
/// Reads an XCLIPModel config.json.
XCLIPConfig load_xclip_config(const std::string& path);

/// CLIPTextConfig from a JSON text (the same rules; `where` names the source in errors).
CLIPTextConfig parse_clip_text_config(const std::string& json_text, const std::string& where);

}  // namespace aniclipart::models
